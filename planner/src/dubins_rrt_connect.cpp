#include "ezlift/planner/dubins_rrt_connect.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>

#include "dubins_nearest_neighbors.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/motion_piece.h"
#include "ezlift/planner/robust_dubins_state_space.h"
#include "publish_solution.h"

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

}  // namespace

DubinsRRTConnect::DubinsRRTConnect(const ob::SpaceInformationPtr& si) : ob::Planner(si, "DubinsRRTConnect") {
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.directed = true;
  specs_.approximateSolutions = false;
  declareParam<double>("range", this, &DubinsRRTConnect::setRange, &DubinsRRTConnect::getRange, "0.:0.01:10.");
  declareParam<unsigned int>("backoffs", this, &DubinsRRTConnect::setBackoffs, &DubinsRRTConnect::getBackoffs, "0:1:10");
  declareParam<unsigned int>("restart_after", this, &DubinsRRTConnect::setRestartAfter,
                             &DubinsRRTConnect::getRestartAfter, "0:100:100000000");
  declareParam<double>("primitive", this, &DubinsRRTConnect::setPrimitive, &DubinsRRTConnect::getPrimitive, "0.:0.05:1.");
  declareParam<bool>("intermediate_states", this, &DubinsRRTConnect::setIntermediateStates,
                     &DubinsRRTConnect::getIntermediateStates, "0,1");
}

DubinsRRTConnect::~DubinsRRTConnect() {
  freeTree(true);
  freeTree(false);
  if (scratch_ != nullptr) si_->freeState(scratch_);
}

void DubinsRRTConnect::setRange(double range) {
  if (!(std::isfinite(range) && range > 0.0)) {
    throw std::invalid_argument("range must be a finite length > 0");  // OMPL's setParam reports false
  }
  range_ = range;
}

void DubinsRRTConnect::setBackoffs(unsigned int backoffs) {
  if (backoffs > kMaxBackoffs) {
    throw std::invalid_argument("backoffs must be at most " + std::to_string(kMaxBackoffs));  // setParam reports false
  }
  backoffs_ = backoffs;
}

void DubinsRRTConnect::setRestartAfter(unsigned int iterations) {
  if (iterations > kMaxRestartAfter) {
    throw std::invalid_argument("restart_after must be at most " + std::to_string(kMaxRestartAfter));
  }
  restart_after_ = iterations;
}

void DubinsRRTConnect::setPrimitive(double probability) {
  if (!(probability >= 0.0 && probability <= 1.0)) {
    throw std::invalid_argument("primitive must be a probability in [0, 1]");  // setParam reports false
  }
  primitive_ = probability;
}

void DubinsRRTConnect::setup() {
  ob::Planner::setup();
  const RobustDubinsStateSpace& space = RobustDubinsStateSpace::of(si_, "DubinsRRTConnect");
  if (!sampler_) sampler_ = si_->allocStateSampler();
  if (scratch_ == nullptr) scratch_ = si_->allocState();
  const ob::SpaceInformation* si = si_.get();
  const NearestNeighborGrid grid = *neighborGridFor(*si);  // a RobustDubinsStateSpace (checked above)
  if (!start_tree_) {
    auto tree = std::make_shared<ExactDubinsNearestNeighbors<Motion*>>(grid);
    // nearest(query) minimises distFun(node, query) = d(node → query): the new edge starts at the node.
    tree->setDistanceFunction([si](const Motion* a, const Motion* b) { return si->distance(a->state, b->state); });
    tree->setDubinsDistance(space.turnRadius(), /*reversed=*/false);
    start_tree_ = tree;
  }
  if (!goal_tree_) {
    auto tree = std::make_shared<ExactDubinsNearestNeighbors<Motion*>>(grid);
    // Swapped: distFun(node, query) = d(query → node), the new edge ends at the node.
    tree->setDistanceFunction([si](const Motion* a, const Motion* b) { return si->distance(b->state, a->state); });
    tree->setDubinsDistance(space.turnRadius(), /*reversed=*/true);
    goal_tree_ = tree;
  }
}

void DubinsRRTConnect::freeTree(bool start_tree) {
  Tree& tree = start_tree ? start_tree_ : goal_tree_;
  (start_tree ? start_nodes_ : goal_nodes_).clear();
  if (!tree) return;
  std::vector<Motion*> motions;
  tree->list(motions);
  for (Motion* m : motions) {
    if (m->state != nullptr) si_->freeState(m->state);
    delete m;
  }
  tree->clear();
}

void DubinsRRTConnect::pruneToRoots(bool start_tree) {
  Tree& tree = start_tree ? start_tree_ : goal_tree_;
  std::vector<Motion*>& nodes = start_tree ? start_nodes_ : goal_nodes_;
  nodes.clear();
  std::vector<Motion*> motions;
  tree->list(motions);
  tree->clear();
  for (Motion* m : motions) {
    if (m->next == nullptr) {
      tree->add(m);
      nodes.push_back(m);
    } else {
      si_->freeState(m->state);
      delete m;
    }
  }
}

void DubinsRRTConnect::clear() {
  ob::Planner::clear();
  if (sampler_) sampler_.reset();
  iteration_ = 0;
  freeTree(true);
  freeTree(false);
}

void DubinsRRTConnect::addGoalRoot(const ob::State* goal) {
  auto* m = new Motion;
  m->state = si_->cloneState(goal);
  addNode(false, m);
}

void DubinsRRTConnect::addNode(bool start_tree, Motion* m) {
  (start_tree ? start_tree_ : goal_tree_)->add(m);
  (start_tree ? start_nodes_ : goal_nodes_).push_back(m);
}

DubinsRRTConnect::Extension DubinsRRTConnect::extend(bool start_tree, const ob::State* target) {
  const RobustDubinsStateSpace& space = RobustDubinsStateSpace::of(si_, "DubinsRRTConnect");
  Motion query;
  query.state = const_cast<ob::State*>(target);  // only read
  Tree& tree = start_tree ? start_tree_ : goal_tree_;
  Motion* near = tree->nearest(&query);
  // Start tree: the path near → target, the new state `reach` along it. Goal tree: the path
  // target → near, the new state `reach` before its end.
  const geometry::DubinsPath path = start_tree ? space.path(near->state, target) : space.path(target, near->state);
  const double length = path.length();
  if (length <= 0.0) return {Growth::kReached, near};  // the tree already holds the target
  // A blocked edge is tried again at half its length, up to backoffs_ times: in a narrow
  // passage the full range rarely fits, and a shorter edge still makes progress.
  double reach = std::min(range_, length);
  for (unsigned int attempt = 0;; ++attempt) {
    const Extension e = extendAlong(start_tree, path, near, target, reach);
    if (e.growth != Growth::kTrapped || attempt >= backoffs_) return e;
    reach *= 0.5;
  }
}

DubinsRRTConnect::Extension DubinsRRTConnect::extendPrimitive(bool start_tree) {
  const RobustDubinsStateSpace& space = RobustDubinsStateSpace::of(si_, "DubinsRRTConnect");
  const std::vector<Motion*>& nodes = start_tree ? start_nodes_ : goal_nodes_;
  Motion* near = nodes[static_cast<std::size_t>(rng_.uniformInt(0, static_cast<int>(nodes.size()) - 1))];
  // One maximum-rate turn or straight of a random length up to the range, flown forward from the
  // node (start tree) or arriving at it (goal tree): the tree grows along the vehicle's own
  // motions, which is how it follows a corridor.
  // The goal tree's motion arriving at the node is a forward motion from the node with its
  // heading reversed and the turn mirrored, flown back: the same geometry::MotionPiece serves.
  constexpr std::array<geometry::Turn, 3> kTurns{geometry::Turn::Left, geometry::Turn::Straight, geometry::Turn::Right};
  const int k = rng_.uniformInt(0, 2);
  geometry::MotionPiece piece;
  piece.start = RobustDubinsStateSpace::toLifted(near->state);
  piece.turn = kTurns[static_cast<std::size_t>(start_tree ? k : 2 - k)];
  piece.length = rng_.uniformReal(0.25, 1.0) * range_;
  piece.turn_radius = space.turnRadius();
  if (!start_tree) piece.start.psi += geometry::kPi;
  geometry::LiftedState t = piece.end();
  if (!start_tree) t.psi -= geometry::kPi;
  RobustDubinsStateSpace::fromLifted(t, scratch_);
  const geometry::DubinsPath path = start_tree ? space.path(near->state, scratch_) : space.path(scratch_, near->state);
  if (path.length() <= 0.0) return {Growth::kTrapped, nullptr};
  return extendAlong(start_tree, path, near, scratch_, range_);
}

DubinsRRTConnect::Extension DubinsRRTConnect::extendAlong(bool start_tree, const geometry::DubinsPath& path,
                                                          Motion* near, const ob::State* target, double reach) {
  const double length = path.length();
  const bool reached = length <= reach;
  // The new edge's arc [begin, end] along `path`: near → new (start tree), new → near (goal tree).
  const double begin = start_tree || reached ? 0.0 : length - reach;
  const double end = !start_tree || reached ? length : reach;
  // Its states in flying order: the arc's ends and, with intermediate_states, the ends of the
  // Dubins path's pieces strictly inside it (each sub-edge is checked on its own).
  // At most four states (the ends and two piece ends): fixed arrays, no allocation per extension.
  std::array<double, 4> at{};
  std::size_t n = 0;
  at[n++] = begin;
  if (intermediate_states_) {
    const double tiny = 1e-9 * std::max(1.0, length);
    double cut = 0.0;
    for (int i = 0; i < 2; ++i) {
      cut += path.lengths[static_cast<std::size_t>(i)];
      if (cut > begin + tiny && cut < end - tiny) at[n++] = cut;
    }
  }
  at[n++] = end;
  std::array<ob::State*, 4> states{};
  for (std::size_t k = 0; k < n; ++k) {
    const bool is_near = start_tree ? k == 0 : k + 1 == n;
    const bool is_target = reached && (start_tree ? k + 1 == n : k == 0);
    if (is_near) continue;
    states[k] = si_->allocState();
    if (is_target) {
      si_->copyState(states[k], target);
    } else {
      RobustDubinsStateSpace::fromLifted(path.stateAt(at[k]), states[k]);
    }
  }
  // Grow outward from `near`, each sub-edge checked in its flying direction; keep the free prefix.
  Motion* last = near;
  std::size_t added = 0;
  for (std::size_t step = 1; step < n; ++step) {
    const std::size_t k = start_tree ? step : n - 1 - step;  // the state this step adds
    const bool free = start_tree ? si_->checkMotion(last->state, states[k]) : si_->checkMotion(states[k], last->state);
    if (!free) break;
    auto* m = new Motion;
    m->state = states[k];
    states[k] = nullptr;
    m->next = last;
    addNode(start_tree, m);
    last = m;
    ++added;
  }
  for (ob::State* st : states) {
    if (st != nullptr) si_->freeState(st);
  }
  if (added == 0) return {Growth::kTrapped, nullptr};
  return {reached && added == n - 1 ? Growth::kReached : Growth::kAdvanced, last};
}

ob::PlannerStatus DubinsRRTConnect::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (goal == nullptr) {
    OMPL_ERROR("%s: unknown type of goal", getName().c_str());
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  if (!sampler_) sampler_ = si_->allocStateSampler();  // clear() drops it
  while (const ob::State* st = pis_.nextStart()) {
    auto* m = new Motion;
    m->state = si_->cloneState(st);
    addNode(true, m);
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
  // The iteration count and the restart schedule persist between calls until clear(), so a
  // search run in slices (ConnectThenRRTstar) restarts as one run would.
  if (iteration_ == 0) {
    allowance_ = restart_after_;
    restart_at_ = allowance_;
  }
  // A start root that is a goal root (start == goal): the empty path. extend() never reports
  // reaching the other tree's root itself, so the search would run out its budget.
  for (Motion* s : start_nodes_) {
    if (s->next != nullptr || start_end != nullptr) continue;
    for (Motion* g : goal_nodes_) {
      if (g->next == nullptr && si_->equalStates(s->state, g->state)) {
        start_end = s;
        goal_end = g;
        break;
      }
    }
  }
  while (start_end == nullptr && !ptc) {
    const std::uint64_t iteration = ++iteration_;
    if (restart_after_ > 0 && iteration == restart_at_) {
      // RRT-Connect's time to a first path is heavy-tailed: trees that grew into dead ends
      // rarely get out. Start both over from their roots, with twice the allowance each time
      // (capped far beyond any budget, so the sum cannot wrap).
      pruneToRoots(true);
      pruneToRoots(false);
      allowance_ = std::min<std::uint64_t>(2 * allowance_, std::uint64_t{1} << 62);
      restart_at_ = iteration + allowance_;
    }
    const unsigned int roots = pis_.getSampledGoalsCount();
    if (roots < kMaxGoalRoots && (iteration % kGoalRootEvery == 0 || roots < goal_tree_->size() / 4) &&
        pis_.haveMoreGoalStates()) {
      if (const ob::State* more = pis_.nextGoal()) addGoalRoot(more);
    }
    Extension e;
    if (rng_.uniform01() < primitive_) {
      e = extendPrimitive(grow_start);
    } else {
      sampler_->sampleUniform(scratch_);
      e = extend(grow_start, scratch_);
    }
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
  last_path_ = path;
  publishSolution(*this, *pdef_, path);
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
