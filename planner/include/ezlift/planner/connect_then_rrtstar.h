#pragma once
/// \file connect_then_rrtstar.h
/// An anytime planner that finds its first path with ezlift's RRT-Connect and then optimises with
/// informed RRT*: RRT-Connect's backward goal tree finds a path in milliseconds where RRT*,
/// growing one forward tree toward a goal state heading out of the domain, can need seconds.

#include <cstdint>
#include <memory>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/RandomNumbers.h>

#include "ezlift/planner/dubins_hybrid_astar.h"
#include "ezlift/planner/dubins_rrt_connect.h"

namespace ezlift::planner {

class SeededInformedRRTstar;

/// `connect-rrtstar`: solve() first runs a DubinsRRTConnect and (with `hybrid_astar`, the
/// default) a DubinsHybridAStar by turns, in slices of 64, 128, ... termination checks for
/// RRT-Connect and 8 times as many for hybrid A*, until one of them finds a path (or the
/// termination condition holds). Then the other search may finish, and `restarts` more
/// RRT-Connect searches run from fresh trees (each of these allowed twice the termination checks
/// spent so far, at least 256: paths in other homotopy classes). Then an OMPL informed RRT* runs
/// on the same problem until the termination condition. Every path found is shortcut
/// (shortcutPath), locally optimised (perturbWaypoints, then shortcut again) and seeds RRT*'s
/// tree as a chain from the start, so RRT*'s informed sampling and pruning start at the best
/// seed's cost. All solutions go to the problem definition, which keeps the cheapest; the
/// intermediate-solution callback sees a strictly decreasing sequence of costs (the first path,
/// then only what improves on the best so far). Every edge of every path is a forward Dubins
/// motion checked in its flying direction (RRT-Connect's, hybrid A*'s and the shortcuts' by the
/// motion validator, RRT*'s as usual; the seeds satisfy SeededInformedRRTstar::seed's
/// precondition).
///
/// Parameters: InformedRRTstar's under their OMPL names (`range`, `goal_bias`, ...; ezlift's
/// RRT* defaults apply), `restarts`, `perturbation_rounds`, `hybrid_astar`, RRT-Connect's with
/// the prefix `connect.` (`connect.range`, `connect.primitive`, ...) and hybrid A*'s with the
/// prefix `astar.` (`astar.step`, `astar.cell`, ...). Budget: like RRT*'s, only through the
/// termination condition, and the restarts' allowance is counted in termination checks, so an
/// iteration-bounded run is deterministic and one run with budget B passes through the state of
/// a run with budget b < B (the Monte Carlo tool reads every budget off one run). Not
/// thread-safe (one solve at a time).
class ConnectThenRRTstar : public ompl::base::Planner {
 public:
  /// The state space must be a RobustDubinsStateSpace (checked at setup()).
  explicit ConnectThenRRTstar(const ompl::base::SpaceInformationPtr& si);

  /// The first-path searches, then informed RRT* until `ptc`. EXACT_SOLUTION when a path was
  /// found (the cheapest is the problem definition's solution); TIMEOUT when none was;
  /// RRT-Connect's status when it found no valid start or goal state.
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  /// Clears the three planners.
  void clear() override;
  /// Passes the problem definition to the three planners and sets them up (RRT* with ezlift's exact
  /// Dubins nearest-neighbour structure).
  void setup() override;
  /// How many more RRT-Connect searches, each from fresh trees and allowed twice the first
  /// search's termination checks (at least 256), run after the first solution; every path found
  /// is shortcut and seeds RRT*'s tree (default 3). Throws std::invalid_argument above
  /// kMaxRestarts.
  void setRestarts(unsigned int restarts);
  /// See setRestarts.
  unsigned int getRestarts() const { return restarts_; }
  /// The largest accepted number of restarts.
  static constexpr unsigned int kMaxRestarts = 64;
  /// Passes of perturbWaypoints over each shortcut seed path (steps of R / 2, R the turn
  /// radius), followed by another shortcut (default 40; 0 = none). Throws std::invalid_argument
  /// above kMaxPerturbationRounds.
  void setPerturbationRounds(unsigned int rounds);
  /// See setPerturbationRounds.
  unsigned int getPerturbationRounds() const { return perturbation_rounds_; }
  /// The largest accepted number of perturbation rounds.
  static constexpr unsigned int kMaxPerturbationRounds = 1000;
  /// Whether hybrid A* takes turns with RRT-Connect for the first path and adds its path to the
  /// seeds (default true).
  void setHybridAStar(bool use) { hybrid_astar_ = use; }
  /// See setHybridAStar.
  bool getHybridAStar() const { return hybrid_astar_; }
  /// Creates now the random generator solve() would otherwise create when its first path is
  /// found (informed RRT*'s sampler, whose seed comes from OMPL's process-wide sequence; see
  /// ompl_seed.h), so that planners made and prepared on one thread in a fixed order take their
  /// seeds in that order wherever they then run (planPath with PlanOptions::threads > 1).
  /// RRT-Connect's samplers after its restarts come from the state space's sampler allocator.
  /// Changes which seeds the generators get, nothing else. Precondition: setup() has run.
  void allocateRandomGenerators();
  /// The planners' graphs.
  void getPlannerData(ompl::base::PlannerData& data) const override;
  /// The problem definition, also given to the three planners.
  void setProblemDefinition(const ompl::base::ProblemDefinitionPtr& pdef) override;

 private:
  // Shortcuts each path (adding and reporting the shorter one) and hands it to the optimiser
  // as a chain of its tree.
  void seedOptimiser(std::vector<ompl::geometric::PathGeometric>& paths,
                     const ompl::base::PlannerTerminationCondition& ptc);

  static constexpr std::uint64_t kRestartFactor = 2;
  static constexpr std::uint64_t kMinRestartEvaluations = 256;
  static constexpr std::uint64_t kFirstSlice = 64;
  // Hybrid A*'s slice is this many times RRT-Connect's, so hybrid A* gets about 4/5 of the
  // time (why 8: docs/design_notes.md).
  static constexpr std::uint64_t kAStarSliceFactor = 8;
  static constexpr std::uint64_t kMaxSlice = std::uint64_t{1} << 40;
  bool hybrid_astar_ = true;
  unsigned int restarts_ = 3;
  unsigned int perturbation_rounds_ = 40;
  ompl::RNG rng_;

  std::shared_ptr<DubinsRRTConnect> connect_;
  std::shared_ptr<DubinsHybridAStar> astar_;
  std::shared_ptr<SeededInformedRRTstar> optimiser_;
};

}  // namespace ezlift::planner
