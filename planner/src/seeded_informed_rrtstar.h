#pragma once
/// \file seeded_informed_rrtstar.h
/// Private to ezlift::planner (not installed): OMPL's informed RRT* with a way to hand it a path
/// found by another planner, so that its informed sampling and pruning start from that path's
/// cost instead of waiting for its own first solution.

#include <vector>

#include <ompl/base/State.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>

#include "dubins_nearest_neighbors.h"

namespace ezlift::planner {

/// og::InformedRRTstar plus seed(). Everything else is OMPL's.
class SeededInformedRRTstar : public ompl::geometric::InformedRRTstar {
 public:
  using ompl::geometric::InformedRRTstar::InformedRRTstar;

  /// Adds `states` (start → goal, flying order) to the tree as a chain hanging from the start
  /// motion equal to states.front(), with costs from the optimization objective; the last state
  /// becomes a goal motion and, when it is cheaper than the tree's best, the best solution.
  ///
  /// Preconditions (the caller's, not checked again here): every motion
  /// states[i] → states[i + 1] has been checked valid by this space information's motion
  /// validator in that direction, and states.back() satisfies the goal. setup() has run.
  /// Returns false, and changes nothing, when states.front() is not a start state of the
  /// problem, the path has fewer than two states, or the last state does not satisfy the goal.
  bool seed(const std::vector<const ompl::base::State*>& states);

  /// Adds the problem's start states to the tree and creates the sampler now, as seed() and
  /// solve() would on first use (their random generator takes its seed from OMPL's process-wide
  /// sequence when it is made). Nothing else changes; a no-op once done. setup() has run.
  void allocateSampler();

  /// Replaces the neighbour structure with DubinsNearestNeighbors on `grid`, as OMPL's
  /// setNearestNeighbors() does (clears the planner, then runs setup()).
  void setDubinsNeighbors(const NearestNeighborGrid& grid) {
    clear();
    auto nn = std::make_shared<DubinsNearestNeighbors<Motion*>>(grid);
    // distanceFunction(a, b) = si_->distance(a->state, b->state), as in OMPL's RRT*.
    nn->setDubinsDistance(RobustDubinsStateSpace::of(si_, "SeededInformedRRTstar").turnRadius(), /*reversed=*/false);
    nn_ = nn;
    setup();
  }
};

}  // namespace ezlift::planner
