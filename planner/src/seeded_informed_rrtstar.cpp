#include "seeded_informed_rrtstar.h"

#include <ompl/base/Goal.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>

namespace ezlift::planner {

namespace ob = ompl::base;

bool SeededInformedRRTstar::seed(const std::vector<const ob::State*>& states) {
  if (states.size() < 2) return false;
  double distance = 0.0;
  if (!pdef_->getGoal()->isSatisfied(states.back(), &distance)) return false;
  allocateSampler();  // the start motions
  Motion* parent = nullptr;
  for (Motion* start : startMotions_) {
    if (si_->equalStates(start->state, states.front())) parent = start;
  }
  if (parent == nullptr) return false;
  for (std::size_t i = 1; i < states.size(); ++i) {
    auto* motion = new Motion(si_);
    si_->copyState(motion->state, states[i]);
    motion->parent = parent;
    motion->incCost = opt_->motionCost(parent->state, motion->state);
    motion->cost = opt_->combineCosts(parent->cost, motion->incCost);
    nn_->add(motion);
    parent->children.push_back(motion);
    parent = motion;
  }
  parent->inGoal = true;
  goalMotions_.push_back(parent);
  if (bestGoalMotion_ == nullptr || opt_->isCostBetterThan(parent->cost, bestCost_)) {
    bestGoalMotion_ = parent;
    bestCost_ = parent->cost;
    if (useTreePruning_) pruneTree(bestCost_);
  }
  return true;
}

void SeededInformedRRTstar::allocateSampler() {
  // RRT*'s solve() adds the problem's start states to the tree and allocates its sampler on
  // entry; with a condition that has already terminated, it does only that (no iteration, no
  // solution added).
  if (startMotions_.empty()) InformedRRTstar::solve(ob::plannerAlwaysTerminatingCondition());
}

}  // namespace ezlift::planner
