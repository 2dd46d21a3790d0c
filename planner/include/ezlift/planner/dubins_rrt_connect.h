#pragma once
/// \file dubins_rrt_connect.h
/// RRT-Connect for the forward-only Dubins space: the start tree grows forward, the goal tree
/// grows *backward* (its edges end at its nodes), so a goal heading out of the domain (the
/// paper's (1, 1, 0) at the domain's corner) does not trap the goal tree.

#include <memory>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/StateSampler.h>
#include <ompl/datastructures/NearestNeighbors.h>

namespace ezlift::planner {

/// A bidirectional RRT (Kuffner & LaValle's RRT-Connect) on a RobustDubinsStateSpace:
/// - start tree: nearest node n by d(n → sample); new state at arc length min(range, d) along
///   the Dubins path n → sample; motion n → new checked.
/// - goal tree (rooted at goal states drawn from the goal, several headings for a free-heading
///   goal region): nearest node n by d(sample → n); new state on the Dubins path sample → n at
///   arc length ≥ d − range from its start (the last `range` of that path); motion new → n
///   checked in that, its flying, direction. Each goal-tree node stores its child toward the goal.
/// - after a node is added to one tree, the other tree is extended greedily toward it (forward
///   for the start tree, backward for the goal tree) until it reaches it or is blocked; reaching
///   it is a connection, i.e. a checked forward motion from a start-tree node to a goal-tree node.
/// The solution start … goal has every edge a forward Dubins motion checked in its own direction
/// by the space information's motion validator; it stops at the first solution (not anytime).
/// Parameters (OMPL's RRTConnect names): `range` (LU, default 0.3), the longest edge added in one
/// extension; `intermediate_states` (default 0): when 1, an extension also adds the ends of its
/// Dubins path's pieces as tree nodes, each sub-edge checked on its own in its flying direction,
/// and keeps the free prefix grown from the tree (so a blocked edge still extends the tree).
/// Nearest neighbours: ExactDubinsNearestNeighbors (exact one-way nearest; the goal tree's
/// distance function is swapped so its queries measure sample → node); the planar grid is taken
/// from NearestNeighborGrid::forThisThread() at setup(). Not thread-safe (one solve at a time).
class DubinsRRTConnect : public ompl::base::Planner {
 public:
  /// The state space must be a RobustDubinsStateSpace (throws std::invalid_argument otherwise
  /// at setup()). Declares the parameters `range` and `intermediate_states`.
  explicit DubinsRRTConnect(const ompl::base::SpaceInformationPtr& si);
  /// Frees both trees.
  ~DubinsRRTConnect() override;

  /// Grows both trees until they connect or `ptc` holds. Returns EXACT_SOLUTION with the path
  /// (start … goal state, every edge a checked forward Dubins motion) added to the problem
  /// definition and reported to its intermediate-solution callback; TIMEOUT when `ptc` ended
  /// the search; INVALID_START / INVALID_GOAL when no valid start / goal state is available;
  /// UNRECOGNIZED_GOAL_TYPE unless the goal is a GoalSampleableRegion (GoalState included).
  /// Trees persist between calls until clear().
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  /// Drops both trees and the input states taken so far.
  void clear() override;
  /// Checks the state space (throws std::invalid_argument unless RobustDubinsStateSpace) and
  /// creates the sampler and the nearest-neighbour structures.
  void setup() override;
  /// Both trees: start-tree vertices tagged 1 (edges parent → child), goal-tree vertices tagged
  /// 2 (edges node → its child toward the goal); roots as start / goal vertices.
  void getPlannerData(ompl::base::PlannerData& data) const override;

  /// Longest edge added in one extension (LU). Throws std::invalid_argument unless finite and > 0
  /// (OMPL's setParam then returns false).
  void setRange(double range);
  /// The longest edge added in one extension (LU; default 0.3).
  double getRange() const { return range_; }
  /// Whether an extension also adds the ends of its Dubins pieces as nodes (default false).
  void setIntermediateStates(bool add) { intermediate_states_ = add; }
  /// See setIntermediateStates.
  bool getIntermediateStates() const { return intermediate_states_; }

 private:
  struct Motion {
    ompl::base::State* state = nullptr;
    /// Start tree: the parent (toward the start). Goal tree: the child (toward the goal).
    Motion* next = nullptr;
  };
  using Tree = std::shared_ptr<ompl::NearestNeighbors<Motion*>>;
  enum class Growth { kTrapped, kAdvanced, kReached };
  struct Extension {
    Growth growth = Growth::kTrapped;
    Motion* added = nullptr;
  };

  /// One extension of the start tree (forward) or the goal tree (backward) toward `target`.
  Extension extend(bool start_tree, const ompl::base::State* target);
  void addGoalRoot(const ompl::base::State* goal);
  void freeTree(Tree& tree);

  ompl::base::StateSamplerPtr sampler_;
  Tree start_tree_;
  Tree goal_tree_;
  double range_ = 0.3;
  bool intermediate_states_ = false;
  ompl::base::State* scratch_ = nullptr;
};

}  // namespace ezlift::planner
