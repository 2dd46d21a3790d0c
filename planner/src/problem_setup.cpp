#include "ezlift/planner/problem_setup.h"

#include <string>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>

#include "ezlift/io/input_error.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/planner/dubins_motion_validator.h"
#include "ezlift/planner/zone_validity_checker.h"
#include "free_heading_goal.h"
#include "planar_heuristic_path_length.h"

namespace ezlift::planner {

namespace ob = ompl::base;

void requireFreeEndpoints(const geometry::Scenario& scenario, const std::string& source_name) {
  for (std::size_t i = 0; i < scenario.zones.size(); ++i) {
    const auto& z = scenario.zones[i];
    if (z.contains(scenario.start)) {
      throw InputError(source_name, "start", "the start state lies inside engagement zone " + std::to_string(i));
    }
    if (scenario.goal.heading) {
      if (z.contains(scenario.goal.state())) {
        throw InputError(source_name, "goal", "the goal state lies inside engagement zone " + std::to_string(i));
      }
    } else {
      // Free heading: some heading is free iff d > min over headings of ρ = minRange().
      const double d = (scenario.goal.position - z.center()).norm();
      if (d <= z.range().minRange()) {
        throw InputError(source_name, "goal",
                         "the goal position is threatened by engagement zone " + std::to_string(i) + " at every heading");
      }
    }
  }
}

ProblemSetup::ProblemSetup(const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
                           MotionValidation motion_validation)
    : scenario_(scenario), checker_(checker), counters_(std::make_shared<CheckCounters>()) {
  requireFreeEndpoints(scenario_, "<scenario>");
  // The checker may be more conservative than the zones (a mesh with a large max_error): a start
  // or goal it calls blocked would only make the planner fail with OMPL's multi-line errors.
  if (!checker_.checkState(scenario_.start).free) {
    throw InputError("<scenario>", "start", "the " + checker_.name() + " checker reports the start state in collision");
  }
  if (scenario_.goal.heading && !checker_.checkState(scenario_.goal.state()).free) {
    throw InputError("<scenario>", "goal", "the " + checker_.name() + " checker reports the goal state in collision");
  }
  geometry::validateScenario(scenario_, "<scenario>");  // a hand-built scenario: R, domain, zones

  space_ = std::make_shared<RobustDubinsStateSpace>(scenario_.vehicle.turn_radius);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, scenario_.domain.x_min);
  bounds.setHigh(0, scenario_.domain.x_max);
  bounds.setLow(1, scenario_.domain.y_min);
  bounds.setHigh(1, scenario_.domain.y_max);
  space_->setBounds(bounds);
  si_ = std::make_shared<ob::SpaceInformation>(space_);
  si_->setStateValidityChecker(std::make_shared<ZoneValidityChecker>(si_, checker_, counters_));
  if (motion_validation == MotionValidation::kPieces) {
    si_->setMotionValidator(std::make_shared<DubinsMotionValidator>(si_, checker_, counters_));
  } else {
    si_->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si_));
  }
  si_->setup();

  pdef_ = std::make_shared<ob::ProblemDefinition>(si_);
  ob::ScopedState<> start(space_);
  RobustDubinsStateSpace::fromLifted(scenario_.start, start.get());
  pdef_->addStartState(start);
  if (scenario_.goal.heading) {
    ob::ScopedState<> goal(space_);
    RobustDubinsStateSpace::fromLifted(scenario_.goal.state(), goal.get());
    auto g = std::make_shared<ob::GoalState>(si_);
    g->setState(goal);
    g->setThreshold(1e-9);
    pdef_->setGoal(g);
  } else {
    pdef_->setGoal(std::make_shared<FreeHeadingGoal>(si_, scenario_.goal.position));
  }
  pdef_->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si_));
}

bool ProblemSetup::goalHasValidState() const {
  const auto* free_heading = dynamic_cast<const FreeHeadingGoal*>(pdef_->getGoal().get());
  return free_heading == nullptr || free_heading->maxSampleCount() > 0;
}

ob::PlannerPtr ProblemSetup::makePlanner(const std::string& name, const std::vector<PlannerParam>& params) {
  if (needsPlanarCostHeuristic(name)) {
    pdef_->setOptimizationObjective(std::make_shared<PlanarHeuristicPathLength>(si_, scenario_.goal.position));
  } else {
    pdef_->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si_));
  }
  ob::PlannerPtr planner = planner::makePlanner(name, si_, params);
  planner->setProblemDefinition(pdef_);
  return planner;
}

}  // namespace ezlift::planner
