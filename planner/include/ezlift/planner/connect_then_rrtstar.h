#pragma once
/// \file connect_then_rrtstar.h
/// The planner `connect-rrtstar`: a first path from ezlift's RRT-Connect and hybrid A*, then
/// informed RRT* (why: docs/planners.md, docs/design_notes.md "connect_then_rrtstar.h").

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

/// `connect-rrtstar`: solve() runs a DubinsRRTConnect and (with `hybrid_astar`) a
/// DubinsHybridAStar (with its obstacle-aware heuristic, `astar.obstacle_heuristic`, on by
/// default) and a coarse one (`coarse_astar`) by turns in growing slices of termination checks
/// until one finds a path, then the other searches (and, after hybrid A*'s path, hybrid A* with
/// the Dubins heuristic alone) for an allowance, then `restarts` more RRT-Connect searches from
/// fresh trees, then an OMPL informed RRT* on the same problem until the termination condition.
/// Every path found is shortcut (shortcutPath), locally optimised (perturbWaypoints) and seeds
/// RRT*'s tree. All solutions go to the problem definition, which keeps the cheapest; the
/// intermediate-solution callback sees strictly decreasing costs. Every edge is a forward Dubins
/// motion checked in its flying direction.
///
/// Parameters: InformedRRTstar's OMPL names (ezlift's RRT* defaults apply), `restarts`,
/// `perturbation_rounds`, `hybrid_astar`, `coarse_astar`, RRT-Connect's with the prefix
/// `connect.` and hybrid A*'s with the prefix `astar.` (the coarse search's follow them). The budget is the termination condition only, and every
/// allowance is counted in termination checks: an iteration-bounded run is deterministic, and a
/// run with budget B passes through the state of a run with budget b < B. Not thread-safe (one
/// solve at a time).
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
  /// Whether a second, coarse hybrid A* takes turns too when `hybrid_astar` is on (default
  /// true): cells, primitive length and heading bins kCoarseFactor times `astar.`'s (its other
  /// parameters are `astar.`'s), the Dubins heuristic alone, no refinement. It finds a path
  /// through passages wide enough for its grid in a fraction of the fine search's time, and
  /// exhausts its grid soon where no gap is wide enough.
  void setCoarseAStar(bool use) { coarse_astar_on_ = use; }
  /// See setCoarseAStar.
  bool getCoarseAStar() const { return coarse_astar_on_; }
  /// How many shifted grids the coarse hybrid A* searches after its first one is exhausted
  /// (DubinsHybridAStar::setShiftedGrids; default 0). Each takes a few tens of milliseconds
  /// where no gap is wide enough, and some find a passage that the first grid cut off. Throws
  /// std::invalid_argument above DubinsHybridAStar::kMaxShiftedGrids.
  void setCoarseShiftedGrids(unsigned int grids);
  /// See setCoarseShiftedGrids.
  unsigned int getCoarseShiftedGrids() const { return coarse_shifted_grids_; }
  /// How the members of a portfolio (planPath with PlanOptions::threads = K > 1) differ beyond
  /// their random numbers (docs/planners.md, "Threads"). True (default): the odd members' fine
  /// hybrid A* takes the other heuristic (astar.obstacle_heuristic flipped) and member i weighs
  /// its heuristic 2^(i/2) times member 0's; false: every member keeps member 0's heuristic and
  /// member i weighs it 2^i times. No effect on one thread (see becomePortfolioMember).
  void setAlternateHeuristics(bool alternate) { alternate_heuristics_ = alternate; }
  /// See setAlternateHeuristics.
  bool getAlternateHeuristics() const { return alternate_heuristics_; }
  /// Makes this planner member `member` of a portfolio (planPath with PlanOptions::threads > 1),
  /// configured as member 0 is: hybrid A* draws no random numbers, so its fine search is changed
  /// as setAlternateHeuristics says (weight capped at DubinsHybridAStar::kMaxWeight). Member 0
  /// is left as it is. Precondition: called once, before setup().
  void becomePortfolioMember(unsigned int member);
  /// The coarse hybrid A*'s scale over `astar.`'s cell, step and heading bins.
  static constexpr unsigned int kCoarseFactor = 2;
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
  // Gives the coarse hybrid A* astar_'s parameters, scaled (see setCoarseAStar).
  void syncCoarseAStar();

  static constexpr std::uint64_t kRestartFactor = 2;
  static constexpr std::uint64_t kMinRestartEvaluations = 256;
  // When hybrid A* found the first path with its obstacle-aware heuristic, the same search with
  // the Dubins heuristic alone gets this many times the restarts' allowance (of 1 and 4, 4 gave
  // the shorter paths at 1 s: docs/benchmarks.md).
  static constexpr std::uint64_t kPlainAStarAllowanceFactor = 4;
  static constexpr std::uint64_t kFirstSlice = 64;
  // Hybrid A*'s slice is this many times RRT-Connect's, so hybrid A* gets about 4/5 of the
  // time (why 8: docs/design_notes.md).
  static constexpr std::uint64_t kAStarSliceFactor = 8;
  // The coarse hybrid A*'s slice, in RRT-Connect's (of 4, 8 and 16, 8 brought the most first
  // paths under 0.1 s) and its refinements (1 was slower: its finer grid took turns from the
  // fine search).
  static constexpr std::uint64_t kCoarseAStarSliceFactor = 8;
  static constexpr unsigned int kCoarseRefinements = 0;
  static constexpr std::uint64_t kMaxSlice = std::uint64_t{1} << 40;
  bool hybrid_astar_ = true;
  bool coarse_astar_on_ = true;
  unsigned int coarse_shifted_grids_ = 0;
  bool alternate_heuristics_ = true;
  unsigned int restarts_ = 3;
  unsigned int perturbation_rounds_ = 40;
  ompl::RNG rng_;

  std::shared_ptr<DubinsRRTConnect> connect_;
  std::shared_ptr<DubinsHybridAStar> astar_;
  std::shared_ptr<DubinsHybridAStar> coarse_astar_;
  std::shared_ptr<SeededInformedRRTstar> optimiser_;
};

}  // namespace ezlift::planner
