#include "ezlift/planner/dubins_rrt_connect.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>

#include "dubins_nearest_neighbors.h"
#include "ezlift/planner/robust_dubins_state_space.h"

namespace ezlift::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// Goal roots drawn from a goal region that can give many (a free-heading goal): a few at once,
// then one more every kGoalRootEvery iterations (or sooner as the goal tree grows), at most
// kMaxGoalRoots in all. More roots keep coming even while the goal tree does not grow: at the
// paper's corner goal (1, 1) only headings in [0, π/2] can be arrived at from inside the domain,
// and a tree of roots with other headings never grows (8 random headings miss that quarter with
// probability (3/4)^8 ≈ 10 %; 64 with probability 1e-8).
constexpr unsigned int kInitialGoalRoots = 8;
constexpr unsigned int kMaxGoalRoots = 64;
constexpr std::uint64_t kGoalRootEvery = 16;

const RobustDubinsStateSpace& dubinsSpace(const ob::SpaceInformationPtr& si) {
  const auto* space = dynamic_cast<const RobustDubinsStateSpace*>(si->getStateSpace().get());
  if (space == nullptr) throw std::invalid_argument("DubinsRRTConnect needs a RobustDubinsStateSpace");
  return *space;
}

}  // namespace

DubinsRRTConnect::DubinsRRTConnect(const ob::SpaceInformationPtr& si) : ob::Planner(si, "DubinsRRTConnect") {
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.directed = true;
  specs_.approximateSolutions = false;
  declareParam<double>("range", this, &DubinsRRTConnect::setRange, &DubinsRRTConnect::getRange, "0.:0.01:10.");
}

DubinsRRTConnect::~DubinsRRTConnect() {
  freeTree(start_tree_);
  freeTree(goal_tree_);
  if (scratch_ != nullptr) si_->freeState(scratch_);
}

void DubinsRRTConnect::setRange(double range) {
  if (!(std::isfinite(range) && range > 0.0)) {
    throw std::invalid_argument("range must be a finite length > 0");  // OMPL's setParam reports false
  }
  range_ = range;
}

void DubinsRRTConnect::setup() {
  ob::Planner::setup();
  dubinsSpace(si_);
  if (!sampler_) sampler_ = si_->allocStateSampler();
  if (scratch_ == nullptr) scratch_ = si_->allocState();
  const ob::SpaceInformation* si = si_.get();
  if (!start_tree_) {
    start_tree_ = std::make_shared<ExactDubinsNearestNeighbors<Motion*>>();
    // nearest(query) minimises distFun(node, query) = d(node → query): the new edge starts at the node.
    start_tree_->setDistanceFunction([si](const Motion* a, const Motion* b) { return si->distance(a->state, b->state); });
  }
  if (!goal_tree_) {
    goal_tree_ = std::make_shared<ExactDubinsNearestNeighbors<Motion*>>();
    // Swapped: distFun(node, query) = d(query → node), the new edge ends at the node.
    goal_tree_->setDistanceFunction([si](const Motion* a, const Motion* b) { return si->distance(b->state, a->state); });
  }
}

void DubinsRRTConnect::freeTree(Tree& tree) {
  if (!tree) return;
  std::vector<Motion*> motions;
  tree->list(motions);
  for (Motion* m : motions) {
    if (m->state != nullptr) si_->freeState(m->state);
    delete m;
  }
  tree->clear();
}

void DubinsRRTConnect::clear() {
  ob::Planner::clear();
  if (sampler_) sampler_.reset();
  freeTree(start_tree_);
  freeTree(goal_tree_);
}

void DubinsRRTConnect::addGoalRoot(const ob::State* goal) {
  auto* m = new Motion;
  m->state = si_->cloneState(goal);
  goal_tree_->add(m);
}

DubinsRRTConnect::Extension DubinsRRTConnect::extend(bool start_tree, const ob::State* target) {
  const RobustDubinsStateSpace& space = dubinsSpace(si_);
  Motion query;
  query.state = const_cast<ob::State*>(target);  // only read
  Tree& tree = start_tree ? start_tree_ : goal_tree_;
  Motion* near = tree->nearest(&query);
  // Start tree: the path near → target, the new state `range` along it. Goal tree: the path
  // target → near, the new state `range` before its end.
  const geometry::DubinsPath path = start_tree ? space.path(near->state, target) : space.path(target, near->state);
  const double length = path.length();
  if (length <= 0.0) return {Growth::kReached, near};  // the tree already holds the target
  const bool reached = length <= range_;
  ob::State* s = si_->allocState();
  if (reached) {
    si_->copyState(s, target);
  } else {
    RobustDubinsStateSpace::fromLifted(path.stateAt(start_tree ? range_ : length - range_), s);
  }
  // The new edge in its flying direction: near → new (start tree), new → near (goal tree).
  const bool free = start_tree ? si_->checkMotion(near->state, s) : si_->checkMotion(s, near->state);
  if (!free) {
    si_->freeState(s);
    return {Growth::kTrapped, nullptr};
  }
  auto* m = new Motion;
  m->state = s;
  m->next = near;
  tree->add(m);
  return {reached ? Growth::kReached : Growth::kAdvanced, m};
}

ob::PlannerStatus DubinsRRTConnect::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (goal == nullptr) {
    OMPL_ERROR("%s: unknown type of goal", getName().c_str());
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  while (const ob::State* st = pis_.nextStart()) {
    auto* m = new Motion;
    m->state = si_->cloneState(st);
    start_tree_->add(m);
  }
  if (start_tree_->size() == 0) {
    OMPL_ERROR("%s: no valid start state", getName().c_str());
    return ob::PlannerStatus::INVALID_START;
  }
  if (goal_tree_->size() == 0) {
    const ob::State* g = pis_.nextGoal(ptc);
    if (g == nullptr) {
      OMPL_ERROR("%s: no valid goal state", getName().c_str());
      return ob::PlannerStatus::INVALID_GOAL;
    }
    addGoalRoot(g);
    // A goal region (free heading): several headings at once.
    while (pis_.getSampledGoalsCount() < kInitialGoalRoots && pis_.haveMoreGoalStates() && !ptc) {
      if (const ob::State* more = pis_.nextGoal()) addGoalRoot(more);
    }
  }

  bool grow_start = true;
  Motion* start_end = nullptr;  // start-tree node of the connection
  Motion* goal_end = nullptr;   // goal-tree node with the same state
  for (std::uint64_t iteration = 1; !ptc; ++iteration) {
    const unsigned int roots = pis_.getSampledGoalsCount();
    if (roots < kMaxGoalRoots && (iteration % kGoalRootEvery == 0 || roots < goal_tree_->size() / 4) &&
        pis_.haveMoreGoalStates()) {
      if (const ob::State* more = pis_.nextGoal()) addGoalRoot(more);
    }
    sampler_->sampleUniform(scratch_);
    const Extension e = extend(grow_start, scratch_);
    if (e.growth != Growth::kTrapped) {
      // Connect: grow the other tree toward the new node until it gets there or is blocked.
      Extension c;
      do {
        c = extend(!grow_start, e.added->state);
      } while (c.growth == Growth::kAdvanced && !ptc);
      if (c.growth == Growth::kReached) {
        start_end = grow_start ? e.added : c.added;
        goal_end = grow_start ? c.added : e.added;
        break;
      }
    }
    grow_start = !grow_start;
  }
  if (start_end == nullptr) return ob::PlannerStatus::TIMEOUT;

  std::vector<Motion*> chain;
  for (Motion* m = start_end; m != nullptr; m = m->next) chain.push_back(m);
  std::reverse(chain.begin(), chain.end());
  for (Motion* m = goal_end->next; m != nullptr; m = m->next) chain.push_back(m);
  auto path = std::make_shared<og::PathGeometric>(si_);
  for (const Motion* m : chain) path->append(m->state);
  if (const auto& report = pdef_->getIntermediateSolutionCallback()) {
    std::vector<const ob::State*> states(path->getStates().begin(), path->getStates().end());
    report(this, states, ob::Cost(path->length()));
  }
  pdef_->addSolutionPath(path, false, 0.0, getName());
  return ob::PlannerStatus::EXACT_SOLUTION;
}

void DubinsRRTConnect::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  std::vector<Motion*> motions;
  if (start_tree_) start_tree_->list(motions);
  for (const Motion* m : motions) {
    if (m->next == nullptr) {
      data.addStartVertex(ob::PlannerDataVertex(m->state, 1));
    } else {
      data.addEdge(ob::PlannerDataVertex(m->next->state, 1), ob::PlannerDataVertex(m->state, 1));
    }
  }
  motions.clear();
  if (goal_tree_) goal_tree_->list(motions);
  for (const Motion* m : motions) {
    if (m->next == nullptr) {
      data.addGoalVertex(ob::PlannerDataVertex(m->state, 2));
    } else {
      data.addEdge(ob::PlannerDataVertex(m->state, 2), ob::PlannerDataVertex(m->next->state, 2));
    }
  }
}

}  // namespace ezlift::planner
