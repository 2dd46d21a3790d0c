#pragma once
/// \file planar_heuristic_path_length.h
/// Path length (LU) as OMPL's objective, with planar-distance heuristics. Internal to the
/// planner library.

#include <cmath>

#include <Eigen/Core>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>

#include "ezlift/planner/robust_dubins_state_space.h"

namespace ezlift::planner {

/// OMPL's PathLengthOptimizationObjective (motion cost = the Dubins length from s1 to s2) whose
/// heuristics are kPlanarHeuristicScale times planar distances instead of Dubins lengths:
/// motionCostHeuristic(s1, s2) from position to position, costToGo(s) from s's position to
/// the goal position. The planar distance is a lower bound of the Dubins length in *both*
/// directions, symmetric and obeys the triangle inequality, so these heuristics are admissible
/// and consistent read in either direction, and the scale (< 1) keeps every informed set of
/// positive measure. Two planners of OMPL 1.5.2 need that on the forward-only Dubins space:
/// - AIT*'s reverse search adds motionCostHeuristic(neighbour, vertex) as the cost from vertex
///   to neighbour; with the asymmetric Dubins length its forward queue becomes inconsistent and
///   it aborts on `!child->hasHadOutgoingEdgePoppedDuringCurrentForwardSearch()`.
/// - SORRT*'s OrderedInfSampler draws batches until one sample's heuristic solution cost is
///   below the current best cost, without looking at the termination condition: once the best
///   cost reaches the Dubins lower bound (an obstacle-free problem), no sample can beat it and
///   it spins past any budget (docs/planners.md). With these heuristics every sample of the planar
///   informed ellipse beats it.
class PlanarHeuristicPathLength : public ompl::base::PathLengthOptimizationObjective {
 public:
  /// 1 − 1e-6: far above rounding, far below any effect on the planners' progress.
  static constexpr double kPlanarHeuristicScale = 1.0 - 1e-6;

  PlanarHeuristicPathLength(const ompl::base::SpaceInformationPtr& si, const Eigen::Vector2d& goal_position)
      : ompl::base::PathLengthOptimizationObjective(si) {
    // costToGo() is not virtual in OMPL 1.5.2: its heuristic is a function object.
    setCostToGoHeuristic([goal = goal_position](const ompl::base::State* state, const ompl::base::Goal*) {
      const geometry::LiftedState s = RobustDubinsStateSpace::toLifted(state);
      return ompl::base::Cost(kPlanarHeuristicScale * std::hypot(goal.x() - s.x, goal.y() - s.y));
    });
  }

  ompl::base::Cost motionCostHeuristic(const ompl::base::State* s1, const ompl::base::State* s2) const override {
    const geometry::LiftedState a = RobustDubinsStateSpace::toLifted(s1), b = RobustDubinsStateSpace::toLifted(s2);
    return ompl::base::Cost(kPlanarHeuristicScale * std::hypot(b.x - a.x, b.y - a.y));
  }
};

}  // namespace ezlift::planner
