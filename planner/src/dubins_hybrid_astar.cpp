#include "ezlift/planner/dubins_hybrid_astar.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/dubins.h"
#include "ezlift/geometry/motion_piece.h"
#include "ezlift/planner/robust_dubins_state_space.h"
#include "lifted_cost_to_go.h"
#include "publish_solution.h"

namespace ezlift::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// Goal states drawn from a goal region that gives many (a free-heading goal).
constexpr unsigned int kMaxGoalStates = 16;

void requirePositiveLength(double value, const char* name) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw std::invalid_argument(std::string(name) + " must be a finite length > 0");  // setParam reports false
  }
}

}  // namespace

DubinsHybridAStar::DubinsHybridAStar(const ob::SpaceInformationPtr& si) : ob::Planner(si, "DubinsHybridAStar") {
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.directed = true;
  specs_.approximateSolutions = false;
  declareParam<double>("step", this, &DubinsHybridAStar::setStep, &DubinsHybridAStar::getStep, "0.005:0.005:0.3");
  declareParam<double>("cell", this, &DubinsHybridAStar::setCell, &DubinsHybridAStar::getCell, "0.005:0.005:0.1");
  declareParam<unsigned int>("headings", this, &DubinsHybridAStar::setHeadings, &DubinsHybridAStar::getHeadings, "1:1:4096");
  declareParam<double>("weight", this, &DubinsHybridAStar::setWeight, &DubinsHybridAStar::getWeight, "1.:0.1:100.");
  declareParam<unsigned int>("refinements", this, &DubinsHybridAStar::setRefinements, &DubinsHybridAStar::getRefinements,
                             "0:1:8");
  declareParam<unsigned int>("near_obstacle_states", this, &DubinsHybridAStar::setNearObstacleStates,
                             &DubinsHybridAStar::getNearObstacleStates, "1:1:16");
  declareParam<unsigned int>("shot_every", this, &DubinsHybridAStar::setShotEvery, &DubinsHybridAStar::getShotEvery,
                             "1:1:1000000");
  declareParam<unsigned int>("shifted_grids", this, &DubinsHybridAStar::setShiftedGrids,
                             &DubinsHybridAStar::getShiftedGrids, "0:1:1000000");
  declareParam<bool>("obstacle_heuristic", this, &DubinsHybridAStar::setObstacleHeuristic,
                     &DubinsHybridAStar::getObstacleHeuristic, "0,1");
}

DubinsHybridAStar::~DubinsHybridAStar() { clear(); }

void DubinsHybridAStar::setStep(double step) {
  requirePositiveLength(step, "step");
  step_ = step;
}

void DubinsHybridAStar::setCell(double cell) {
  requirePositiveLength(cell, "cell");
  cell_ = cell;
}

void DubinsHybridAStar::setHeadings(unsigned int headings) {
  if (headings < 1 || headings > kMaxHeadings) {
    throw std::invalid_argument("headings must lie in [1, " + std::to_string(kMaxHeadings) + "]");
  }
  headings_ = headings;
}

void DubinsHybridAStar::setWeight(double weight) {
  if (!(std::isfinite(weight) && weight >= 1.0 && weight <= kMaxWeight)) {
    throw std::invalid_argument("weight must lie in [1, 100]");
  }
  weight_ = weight;
}

void DubinsHybridAStar::setShotEvery(unsigned int every) {
  if (every < 1 || every > kMaxShotEvery) {
    throw std::invalid_argument("shot_every must lie in [1, " + std::to_string(kMaxShotEvery) + "]");
  }
  shot_every_ = every;
}

void DubinsHybridAStar::setObstacleHeuristic(bool on) {
  if (on == obstacle_heuristic_) return;
  obstacle_heuristic_ = on;
  freeNodes();  // a search under way is ordered by the other heuristic: the next solve() starts afresh
}

void DubinsHybridAStar::setRefinements(unsigned int refinements) {
  if (refinements > kMaxRefinements) {
    throw std::invalid_argument("refinements must be at most " + std::to_string(kMaxRefinements));
  }
  refinements_ = refinements;
}

void DubinsHybridAStar::setNearObstacleStates(unsigned int states) {
  if (states < 1 || states > kMaxNearObstacleStates) {
    throw std::invalid_argument("near_obstacle_states must lie in [1, " + std::to_string(kMaxNearObstacleStates) + "]");
  }
  near_obstacle_states_ = states;
}

void DubinsHybridAStar::setShiftedGrids(unsigned int grids) {
  if (grids > kMaxShiftedGrids) {
    throw std::invalid_argument("shifted_grids must be at most " + std::to_string(kMaxShiftedGrids));
  }
  shifted_grids_ = grids;
}

void DubinsHybridAStar::setup() {
  ob::Planner::setup();
  RobustDubinsStateSpace::of(si_, "DubinsHybridAStar");
}

void DubinsHybridAStar::freeNodes() {
  for (ob::State* s : data_states_) si_->freeState(s);
  data_states_.clear();
  nodes_.clear();
  cells_.clear();
  open_ = {};
  searching_ = false;
}

void DubinsHybridAStar::clear() {
  ob::Planner::clear();
  freeNodes();
  for (ob::State* g : goals_) si_->freeState(g);
  goals_.clear();
  goal_states_.clear();
  for (ob::State** s : {&from_, &to_}) {
    if (*s != nullptr) si_->freeState(*s);
    *s = nullptr;
  }
  cost_to_go_.reset();
  if (start_ != nullptr) si_->freeState(start_);
  start_ = nullptr;
}

DubinsHybridAStar::CellKey DubinsHybridAStar::cellKey(const geometry::LiftedState& s) const {
  const ob::RealVectorBounds& bounds = si_->getStateSpace()->as<ob::SE2StateSpace>()->getBounds();
  constexpr double kLimit = 4.611686018427387904e18;  // 2^62
  const auto index = [&](double v, double low) {
    return static_cast<std::int64_t>(std::clamp(std::floor((v - low) / level_cell_), -kLimit, kLimit));
  };
  const double per_cell = geometry::kTwoPi / level_headings_;
  auto ih = static_cast<std::uint32_t>(std::floor(geometry::wrapToTwoPi(s.psi + shift_psi_ * per_cell) / per_cell));
  if (ih >= level_headings_) ih = 0;  // ψ rounding to 2π
  return {index(s.x + shift_x_ * level_cell_, bounds.low[0]), index(s.y + shift_y_ * level_cell_, bounds.low[1]), ih};
}

double DubinsHybridAStar::heuristic(const geometry::LiftedState& state, std::size_t* goal_index, double* to_goal) const {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < goal_states_.size(); ++i) {
    const double d = geometry::shortestDubinsDistance(state, goal_states_[i], turn_radius_);
    if (d < best) {
      best = d;
      *goal_index = i;
    }
  }
  *to_goal = best;
  if (obstacle_heuristic_ && cost_to_go_) best = std::max(best, cost_to_go_->at(state));
  return best;
}

bool DubinsHybridAStar::checkMotion(const geometry::LiftedState& from, const geometry::LiftedState& to) {
  if (from_ == nullptr) from_ = si_->allocState();
  if (to_ == nullptr) to_ = si_->allocState();
  RobustDubinsStateSpace::fromLifted(from, from_);
  RobustDubinsStateSpace::fromLifted(to, to_);
  return si_->checkMotion(from_, to_);
}

bool DubinsHybridAStar::beginSearch(const ob::PlannerTerminationCondition& ptc) {
  if (const ob::State* s = pis_.nextStart()) {
    if (start_ == nullptr) start_ = si_->cloneState(s);
  }
  if (start_ == nullptr) return false;
  if (goals_.empty()) {
    if (const ob::State* g = pis_.nextGoal(ptc)) goals_.push_back(si_->cloneState(g));
    while (!goals_.empty() && goals_.size() < kMaxGoalStates && pis_.haveMoreGoalStates() && !ptc) {
      if (const ob::State* g = pis_.nextGoal()) goals_.push_back(si_->cloneState(g));
    }
  }
  if (goals_.empty()) return false;
  turn_radius_ = RobustDubinsStateSpace::of(si_, "DubinsHybridAStar").turnRadius();
  goal_states_.clear();
  for (const ob::State* g : goals_) goal_states_.push_back(RobustDubinsStateSpace::toLifted(g));
  if (obstacle_heuristic_ && !cost_to_go_) {
    // The field guides and proves nothing: fewer heading cells than it needs still get its bins.
    cost_to_go_ = std::make_shared<const LiftedCostToGo>(*si_, std::vector<const ob::State*>(goals_.begin(), goals_.end()),
                                                         2.0 * cell_, std::max(LiftedCostToGo::kMinHeadings, headings_));
  }
  expanded_ = 0;
  shiftTo(0);
  return true;
}

void DubinsHybridAStar::restartAt(unsigned int level) {
  const std::uint64_t expanded = expanded_;
  freeNodes();
  level_ = level;
  const double scale = std::pow(kRefinementFactor, static_cast<double>(level));
  level_cell_ = cell_ * grid_scale_ * scale;
  level_headings_ = static_cast<unsigned int>(
      std::min<double>(kMaxHeadings, std::ceil(headings_ / scale - 1e-9)));
  level_capacity_ = std::min<unsigned int>(near_obstacle_states_, 1u << std::min(level, 4u));
  const geometry::LiftedState start = RobustDubinsStateSpace::toLifted(start_);
  push(start, 0, 0.0, cellKey(start), 1);
  searching_ = true;
  expanded_ = expanded;
}

void DubinsHybridAStar::shiftTo(unsigned int grid) {
  grid_ = grid;
  // Roberts' R4 sequence: point k is frac(1/2 + k / φ^i), i = 1 … 4, with φ the real root of
  // x^5 = x + 1. Grid 0 is the unshifted one.
  constexpr double kPhi = 1.1673039782614187;
  const auto coordinate = [&](int i) {
    if (grid == 0) return 0.5;
    const double a = 1.0 / std::pow(kPhi, i);
    const double v = 0.5 + static_cast<double>(grid) * a;
    return v - std::floor(v);
  };
  shift_x_ = grid == 0 ? 0.0 : coordinate(1);
  shift_y_ = grid == 0 ? 0.0 : coordinate(2);
  shift_psi_ = grid == 0 ? 0.0 : coordinate(3);
  grid_scale_ = std::pow(2.0, coordinate(4) - 0.5);
  restartAt(0);
}

double DubinsHybridAStar::currentStep() const {
  return step_ * grid_scale_ * std::pow(kRefinementFactor, static_cast<double>(level_));
}

bool DubinsHybridAStar::admits(const CellKey& key, double g, unsigned int capacity) const {
  const auto it = cells_.find(key);
  if (it == cells_.end()) return true;
  const Cell& c = it->second;
  if (g < nodes_[c.best].g) return true;
  if (capacity <= 1) return false;
  if (c.extra.size() + 1 < capacity) return true;
  for (const std::size_t k : c.extra) {
    if (g < nodes_[k].g) return true;
  }
  return false;
}

void DubinsHybridAStar::push(const geometry::LiftedState& state, std::size_t parent, double g, const CellKey& key,
                             unsigned int capacity) {
  std::size_t goal_index = 0;
  double to_goal = 0.0;
  const double h = heuristic(state, &goal_index, &to_goal);
  const std::size_t index = nodes_.size();
  nodes_.push_back({state, parent, g, goal_index, to_goal, true});
  const auto [it, fresh] = cells_.try_emplace(key, Cell{index, {}});
  if (!fresh) {
    Cell& c = it->second;
    // The cell keeps its cheapest state and, near obstacles, up to capacity − 1 others; a state
    // that drops out is superseded (skipped when popped). Precondition: admits() said yes.
    std::size_t dropped = index;
    if (g < nodes_[c.best].g) {
      dropped = c.best;
      c.best = index;
    } else {
      dropped = index;
    }
    if (dropped != index || capacity > 1) {
      if (capacity > 1 && c.extra.size() + 1 < capacity) {
        c.extra.push_back(dropped);
        dropped = nodes_.size();  // nothing dropped
      } else if (capacity > 1 && !c.extra.empty()) {
        auto worst = std::max_element(c.extra.begin(), c.extra.end(),
                                      [&](std::size_t a, std::size_t b) { return nodes_[a].g < nodes_[b].g; });
        if (nodes_[dropped].g < nodes_[*worst].g) std::swap(dropped, *worst);
      }
    }
    if (dropped < nodes_.size()) nodes_[dropped].alive = false;
  }
  open_.emplace(g + weight_ * h, index);
}

ob::PlannerStatus DubinsHybridAStar::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  const RobustDubinsStateSpace& space = RobustDubinsStateSpace::of(si_, "DubinsHybridAStar");
  if (dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get()) == nullptr) {
    OMPL_ERROR("%s: unknown type of goal", getName().c_str());
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  if (!searching_ && !beginSearch(ptc)) {
    if (start_ == nullptr) {
      OMPL_ERROR("%s: no valid start state", getName().c_str());
      return ob::PlannerStatus::INVALID_START;
    }
    OMPL_ERROR("%s: no valid goal state", getName().c_str());
    return ob::PlannerStatus::INVALID_GOAL;
  }

  constexpr std::array<geometry::Turn, 3> kTurns{geometry::Turn::Left, geometry::Turn::Straight, geometry::Turn::Right};
  std::optional<std::size_t> reached;
  double step = currentStep();
  bool exhausted = false;
  while (!ptc) {
    // The next node: the best open one that is still the cheapest of its cell (a superseded one
    // is dropped without a termination check: one check per expansion, the unit of
    // ConnectThenRRTstar's slices).
    std::optional<std::size_t> next;
    while (!next) {
      if (open_.empty()) {
        // The grid is exhausted. One state per cell can prune the only state that fits a narrow
        // passage: search again with shorter primitives (finer in position and heading), then
        // on shifted grids.
        if (level_ < refinements_) {
          restartAt(level_ + 1);
        } else if (grid_ < shifted_grids_) {
          shiftTo(grid_ + 1);
        } else {
          break;
        }
        step = currentStep();
        continue;
      }
      const std::size_t top = open_.top().second;
      open_.pop();
      if (nodes_[top].alive) next = top;
    }
    if (!next) {
      exhausted = true;
      break;
    }
    const std::size_t i = *next;
    ++expanded_;
    const geometry::LiftedState state = nodes_[i].state;  // nodes_ may grow below
    const double g_parent = nodes_[i].g;
    if ((nodes_[i].to_goal <= 3.0 * step || (expanded_ - 1) % shot_every_ == 0) &&
        checkMotion(state, goal_states_[nodes_[i].goal])) {
      reached = i;
      break;
    }
    geometry::MotionPiece piece;
    piece.start = state;
    piece.length = step;
    piece.turn_radius = space.turnRadius();
    // The three children that some cell would keep, checked; a blocked primitive marks the
    // node as near an obstacle, whose children may share cells (refined levels only).
    std::array<bool, 3> kept{false, false, false};
    std::array<geometry::LiftedState, 3> kept_state{};
    std::array<double, 3> kept_g{};
    std::array<CellKey, 3> kept_key{};
    bool blocked = false;
    for (std::size_t t = 0; t < kTurns.size(); ++t) {
      piece.turn = kTurns[t];
      const geometry::LiftedState child = RobustDubinsStateSpace::asStored(piece.end());
      const double g = g_parent + geometry::shortestDubinsDistance(state, child, space.turnRadius());
      const CellKey child_key = cellKey(child);
      if (!admits(child_key, g, level_capacity_)) continue;
      if (!checkMotion(state, child)) {
        blocked = true;
        continue;
      }
      kept[t] = true;
      kept_state[t] = child;
      kept_g[t] = g;
      kept_key[t] = child_key;
    }
    const unsigned int capacity = blocked ? level_capacity_ : 1;
    for (std::size_t t = 0; t < kTurns.size(); ++t) {
      if (kept[t] && admits(kept_key[t], kept_g[t], capacity)) push(kept_state[t], i, kept_g[t], kept_key[t], capacity);
    }
  }
  if (!reached) {
    if (!exhausted) return ob::PlannerStatus::TIMEOUT;  // the search resumes at the next call
    searching_ = false;
    OMPL_INFORM("%s: no path at the finest grid (%llu nodes expanded)", getName().c_str(),
                static_cast<unsigned long long>(expanded_));
    return ob::PlannerStatus::ABORT;
  }

  std::vector<std::size_t> chain;
  for (std::size_t k = *reached;; k = nodes_[k].parent) {
    chain.push_back(k);
    if (k == 0) break;
  }
  std::reverse(chain.begin(), chain.end());
  auto path = std::make_shared<og::PathGeometric>(si_);
  ob::State* s = si_->allocState();
  for (const std::size_t k : chain) {
    if (k == 0) {
      path->append(start_);  // the problem's own start state (a yaw of π stays π)
      continue;
    }
    RobustDubinsStateSpace::fromLifted(nodes_[k].state, s);
    path->append(s);  // copied
  }
  si_->freeState(s);
  path->append(goals_[nodes_[*reached].goal]);
  last_path_ = path;
  open_ = {};
  searching_ = false;  // the next call searches afresh
  publishSolution(*this, *pdef_, path);
  return ob::PlannerStatus::EXACT_SOLUTION;
}

void DubinsHybridAStar::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  if (nodes_.empty()) return;
  // One OMPL state per node (PlannerData tells vertices apart by their state's address), kept
  // until the nodes go.
  while (data_states_.size() < nodes_.size()) data_states_.push_back(si_->allocState());
  for (std::size_t k = 0; k < nodes_.size(); ++k) RobustDubinsStateSpace::fromLifted(nodes_[k].state, data_states_[k]);
  data.addStartVertex(ob::PlannerDataVertex(data_states_.front()));
  for (std::size_t k = 1; k < nodes_.size(); ++k) {
    data.addEdge(ob::PlannerDataVertex(data_states_[nodes_[k].parent]), ob::PlannerDataVertex(data_states_[k]));
  }
}

}  // namespace ezlift::planner
