#pragma once
/// \file dubins_rrt_connect.h
/// RRT-Connect for the forward-only Dubins space whose goal tree grows *backward* (the planner
/// `rrtconnect`). Why not OMPL's: docs/planners.md.

#include <cstdint>
#include <memory>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/StateSampler.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/RandomNumbers.h>

#include "ezlift/geometry/dubins.h"

namespace ezlift::planner {

/// A bidirectional RRT (Kuffner & LaValle's RRT-Connect) on a RobustDubinsStateSpace. The start
/// tree grows forward (new state on the Dubins path nearest → sample); the goal tree, rooted at
/// goal states drawn from the goal, grows backward (new state on the last `range` of the Dubins
/// path sample → nearest); after each addition the other tree extends greedily toward the new
/// node, and reaching it connects the trees. Every edge of the solution (start … goal) is a
/// forward Dubins motion checked by the motion validator in its flying direction. Parameters:
/// `range` (LU), `intermediate_states`, and for narrow passages `primitive`, `backoffs` and
/// `restart_after` (see their setters; why: docs/design_notes.md, "dubins_rrt_connect.h").
/// Nearest neighbours are exact one-way Dubins distances. Stops at the first solution (not
/// anytime). Not thread-safe (one solve at a time).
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
  /// Trees, the iteration count and the restart schedule persist between calls until clear().
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  /// Drops both trees and the input states taken so far.
  void clear() override;
  /// Checks the state space (throws std::invalid_argument unless RobustDubinsStateSpace) and
  /// creates the sampler and the nearest-neighbour structures.
  void setup() override;
  /// Both trees: start-tree vertices tagged 1 (edges parent → child), goal-tree vertices tagged
  /// 2 (edges node → its child toward the goal); roots as start / goal vertices.
  void getPlannerData(ompl::base::PlannerData& data) const override;

  /// The path of the last solve() that found one (null before); clear() keeps it.
  const std::shared_ptr<ompl::geometric::PathGeometric>& lastSolutionPath() const { return last_path_; }

  /// Longest edge added in one extension (LU). Throws std::invalid_argument unless finite and > 0
  /// (OMPL's setParam then returns false).
  void setRange(double range);
  /// The longest edge added in one extension (LU; default 0.3).
  double getRange() const { return range_; }
  /// How many times a blocked extension is retried at half its previous length before the tree
  /// counts as trapped (default 1: one retry at range / 2). Throws std::invalid_argument above
  /// kMaxBackoffs.
  void setBackoffs(unsigned int backoffs);
  /// See setBackoffs.
  unsigned int getBackoffs() const { return backoffs_; }
  /// The largest accepted restart_after (OMPL reads "-1" for an unsigned parameter as 2^32 − 1).
  static constexpr unsigned int kMaxRestartAfter = 100000000;
  /// The largest accepted backoffs (an edge of range / 2^10).
  static constexpr unsigned int kMaxBackoffs = 10;
  /// Iterations after which a search without a path starts over from the trees' roots (start
  /// and goal states kept, every other node dropped); each later allowance is twice the one
  /// before (default 1000; 0 = never). Throws std::invalid_argument above kMaxRestartAfter.
  void setRestartAfter(unsigned int iterations);
  /// See setRestartAfter.
  unsigned int getRestartAfter() const { return restart_after_; }
  /// The probability that an iteration, instead of sampling a target, grows a random node of
  /// the tree by one maximum-rate turn or straight (flown from it in the start tree, arriving at
  /// it in the goal tree) of a random length in [range / 4, range] (default 0.3). Throws
  /// std::invalid_argument outside [0, 1].
  void setPrimitive(double probability);
  /// See setPrimitive.
  double getPrimitive() const { return primitive_; }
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
  /// Retries a blocked extension at half the length (backoffs_ times).
  Extension extend(bool start_tree, const ompl::base::State* target);
  /// One attempt: a new edge of length min(reach, path length) along `path` (near → target for
  /// the start tree, target → near for the goal tree), cut at the path's piece ends with
  /// intermediate_states; the free prefix from `near` is kept.
  Extension extendAlong(bool start_tree, const geometry::DubinsPath& path, Motion* near, const ompl::base::State* target,
                        double reach);
  void addGoalRoot(const ompl::base::State* goal);
  /// Frees every node of the start tree (true) or the goal tree (false).
  void freeTree(bool start_tree);
  /// Adds a node to a tree and to its node list.
  void addNode(bool start_tree, Motion* m);
  /// Grows a random node of a tree by one random motion primitive (see setPrimitive).
  Extension extendPrimitive(bool start_tree);
  /// Drops every node of a tree but its roots (the start states / goal roots).
  void pruneToRoots(bool start_tree);

  ompl::base::StateSamplerPtr sampler_;
  Tree start_tree_;
  Tree goal_tree_;
  std::vector<Motion*> start_nodes_;  // the trees' nodes, for picking one at random
  std::vector<Motion*> goal_nodes_;
  double range_ = 0.3;
  unsigned int backoffs_ = 1;
  unsigned int restart_after_ = 1000;
  double primitive_ = 0.3;
  ompl::RNG rng_;
  std::uint64_t iteration_ = 0;   // iterations since clear()
  std::uint64_t allowance_ = 0;   // iterations until the next restart, after the last one
  std::uint64_t restart_at_ = 0;  // the iteration of the next restart
  bool intermediate_states_ = false;
  ompl::base::State* scratch_ = nullptr;
  std::shared_ptr<ompl::geometric::PathGeometric> last_path_;
};

}  // namespace ezlift::planner
