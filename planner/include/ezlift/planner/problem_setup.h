#pragma once
/// \file problem_setup.h
/// The OMPL problem of a scenario, in the style of OMPL's SimpleSetup: ezlift's forward Dubins
/// state space, space information with ezlift's validity checker and motion validator, the
/// problem definition with the exact goal, and planners made on it.

#include <memory>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>

#include "ezlift/geometry/collision_checker.h"
#include "ezlift/geometry/scenario.h"
#include "ezlift/planner/check_counters.h"
#include "ezlift/planner/planner_factory.h"
#include "ezlift/planner/robust_dubins_state_space.h"

namespace ezlift::planner {

/// How motions are validated.
enum class MotionValidation {
  kPieces,   ///< ezlift: each straight/helical piece of the Dubins path checked whole (sound)
  kDiscrete  ///< OMPL's DiscreteMotionValidator at its default resolution (the paper's set-up; not sound)
};

/// Throws ezlift::InputError when the scenario's start state, or its goal (for a free goal
/// heading: every heading at the goal position), lies inside an engagement zone.
void requireFreeEndpoints(const geometry::Scenario& scenario, const std::string& source_name);

/// The planning problem of one scenario with one collision checker:
/// - state space: RobustDubinsStateSpace with the scenario's turn radius, its (x, y) bounds the
///   scenario's domain (LU, the scenario's frame; yaw = ψ in rad);
/// - space information: ZoneValidityChecker and (kPieces) DubinsMotionValidator on `checker`, or
///   (kDiscrete) OMPL's DiscreteMotionValidator; set up;
/// - problem definition: the scenario's start; the exact goal (a GoalState with threshold 1e-9
///   for a goal heading, else a FreeHeadingGoal at the goal position, any heading); the
///   objective path length (PathLengthOptimizationObjective, forward Dubins length);
/// - planners by name (makePlanner), configured from this setup alone: the tree planners' exact
///   nearest-neighbour structures take their planar grid from this state space (its bounds,
///   cells of 1/24 of the domain's longer side), whatever other setups exist.
///
/// Errors: the constructor throws ezlift::InputError (file "<scenario>") for endpoints inside a
/// zone (requireFreeEndpoints), a start (or fixed-heading goal) that `checker` reports in
/// collision, and a scenario validateScenario refuses, in that order; makePlanner as
/// planner_factory.h's makePlanner.
///
/// Precondition: `checker` outlives the setup (it is used by reference); the scenario is copied.
/// Thread-safety: a setup and its planners are used by one thread at a time (one solve at a
/// time); setups share nothing, so setups on different threads are independent (only `checker`
/// is shared when it is the same object, read-only). Random numbers are OMPL's, process-wide:
/// see ompl_seed.h.
class ProblemSetup {
 public:
  /// Builds and checks the problem (see the class comment for what it holds and throws).
  ProblemSetup(const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
               MotionValidation motion_validation = MotionValidation::kPieces);
  ProblemSetup(const ProblemSetup&) = delete;
  ProblemSetup& operator=(const ProblemSetup&) = delete;

  /// The scenario (a copy).
  const geometry::Scenario& scenario() const { return scenario_; }
  /// The checker every query goes to.
  const geometry::CollisionChecker& checker() const { return checker_; }
  /// ezlift's forward Dubins state space of the scenario.
  const std::shared_ptr<RobustDubinsStateSpace>& stateSpace() const { return space_; }
  /// Its space information (validity checker, motion validator), set up.
  const ompl::base::SpaceInformationPtr& spaceInformation() const { return si_; }
  /// Start, exact goal and path-length objective.
  const ompl::base::ProblemDefinitionPtr& problemDefinition() const { return pdef_; }
  /// Queries made by the validity checker and the motion validator so far.
  const CheckCounters& counters() const { return *counters_; }

  /// False when the goal has no valid state for the planners: a free-heading goal none of whose
  /// kFreeHeadingGoalScan scanned headings `checker` accepts (no planner may be run then; FMT*
  /// would crash). True for a fixed-heading goal (checked by the constructor).
  bool goalHasValidState() const;

  /// makePlanner(name, spaceInformation(), params), given this problem definition. For a planner
  /// that needsPlanarCostHeuristic, the objective becomes the path length with planar-distance
  /// heuristics first (otherwise the exact one): one planner per setup at a time. Throws as
  /// makePlanner (field "--planner" or "--param").
  ompl::base::PlannerPtr makePlanner(const std::string& name, const std::vector<PlannerParam>& params = {});

 private:
  geometry::Scenario scenario_;
  const geometry::CollisionChecker& checker_;
  std::shared_ptr<RobustDubinsStateSpace> space_;
  ompl::base::SpaceInformationPtr si_;
  ompl::base::ProblemDefinitionPtr pdef_;
  std::shared_ptr<CheckCounters> counters_;
};

}  // namespace ezlift::planner
