#include "ezlift/planner/connect_then_rrtstar.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>

#include "dubins_nearest_neighbors.h"
#include "ezlift/planner/path_shortcut.h"
#include "ezlift/planner/robust_dubins_state_space.h"
#include "ezlift/planner/waypoint_perturbation.h"
#include "publish_solution.h"
#include "seeded_informed_rrtstar.h"

namespace ezlift::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

ConnectThenRRTstar::ConnectThenRRTstar(const ob::SpaceInformationPtr& si)
    : ob::Planner(si, "ConnectThenRRTstar"),
      connect_(std::make_shared<DubinsRRTConnect>(si)),
      astar_(std::make_shared<DubinsHybridAStar>(si)),
      coarse_astar_(std::make_shared<DubinsHybridAStar>(si)),
      optimiser_(std::make_shared<SeededInformedRRTstar>(si)) {
  // Its fine hybrid A* takes turns with RRT-Connect for the first path: its first grid, one
  // refinement and one state per cell (astar.refinements 1, astar.near_obstacle_states 1). The
  // standalone planner's deeper refinement schedule kept hybrid A* searching where it used to
  // give up, and so took slices from RRT-Connect: first paths came up to 3x later on some N = 24
  // scenarios.
  astar_->setRefinements(1);
  astar_->setNearObstacleStates(1);
  // And the obstacle-aware heuristic (astar.obstacle_heuristic; planner/src/lifted_cost_to_go.h):
  // on 41 slow scenarios of the Monte Carlo study it brought 39 first paths under 0.1 s instead
  // of 32 (docs/benchmarks.md). After such a first path the Dubins-heuristic search runs too.
  astar_->setObstacleHeuristic(true);
  // The coarse hybrid A* (`coarse_astar`; its parameters follow astar_'s: syncCoarseAStar) has
  // cells, primitives and heading bins kCoarseFactor times astar_'s, the Dubins heuristic alone
  // and no refinement. Standalone, on the 53 scenarios of issue 19's Monte Carlo study with no
  // first path by 0.1 s, it found 17 paths and exhausted its grid on the others, in 44 ms on
  // average; taking turns here it brought 21 and 18 of them (seeds 1 and 2) under 0.1 s instead of
  // 12 and 6 (docs/benchmarks.md).
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.directed = true;
  specs_.optimizingPaths = true;
  specs_.approximateSolutions = false;
  specs_.canReportIntermediateSolutions = true;
  params().include(optimiser_->params());
  params().include(connect_->params(), "connect");
  params().include(astar_->params(), "astar");
  declareParam<bool>("hybrid_astar", this, &ConnectThenRRTstar::setHybridAStar, &ConnectThenRRTstar::getHybridAStar, "0,1");
  declareParam<bool>("coarse_astar", this, &ConnectThenRRTstar::setCoarseAStar, &ConnectThenRRTstar::getCoarseAStar, "0,1");
  declareParam<unsigned int>("coarse_shifted_grids", this, &ConnectThenRRTstar::setCoarseShiftedGrids,
                             &ConnectThenRRTstar::getCoarseShiftedGrids, "0:1:1000000");
  declareParam<bool>("alternate_heuristics", this, &ConnectThenRRTstar::setAlternateHeuristics,
                     &ConnectThenRRTstar::getAlternateHeuristics, "0,1");
  declareParam<unsigned int>("restarts", this, &ConnectThenRRTstar::setRestarts, &ConnectThenRRTstar::getRestarts, "0:1:64");
  declareParam<unsigned int>("perturbation_rounds", this, &ConnectThenRRTstar::setPerturbationRounds,
                             &ConnectThenRRTstar::getPerturbationRounds, "0:10:1000");
}

void ConnectThenRRTstar::setRestarts(unsigned int restarts) {
  if (restarts > kMaxRestarts) throw std::invalid_argument("restarts must be at most " + std::to_string(kMaxRestarts));
  restarts_ = restarts;
}

void ConnectThenRRTstar::setCoarseShiftedGrids(unsigned int grids) {
  if (grids > DubinsHybridAStar::kMaxShiftedGrids) {
    throw std::invalid_argument("coarse_shifted_grids must be at most " + std::to_string(DubinsHybridAStar::kMaxShiftedGrids));
  }
  coarse_shifted_grids_ = grids;
}

void ConnectThenRRTstar::setPerturbationRounds(unsigned int rounds) {
  if (rounds > kMaxPerturbationRounds) {
    throw std::invalid_argument("perturbation_rounds must be at most " + std::to_string(kMaxPerturbationRounds));
  }
  perturbation_rounds_ = rounds;
}

void ConnectThenRRTstar::setProblemDefinition(const ob::ProblemDefinitionPtr& pdef) {
  ob::Planner::setProblemDefinition(pdef);
  connect_->setProblemDefinition(pdef);
  astar_->setProblemDefinition(pdef);
  coarse_astar_->setProblemDefinition(pdef);
  optimiser_->setProblemDefinition(pdef);
}

void ConnectThenRRTstar::setup() {
  ob::Planner::setup();
  // Exact Dubins neighbours (OMPL's default structure re-solves O(n log k) Dubins paths per
  // query) on the grid of this problem's state space, as for RRT*.
  if (const auto grid = neighborGridFor(*si_)) optimiser_->setDubinsNeighbors(*grid);
  connect_->setup();
  astar_->setup();
  syncCoarseAStar();
  coarse_astar_->setup();
  optimiser_->setup();
}

void ConnectThenRRTstar::syncCoarseAStar() {
  // The parameters that are not scaled: `astar.`'s values, set only where they differ (a setter
  // may drop a search under way).
  static const std::set<std::string> kOwn{"cell", "step", "headings", "refinements", "obstacle_heuristic", "shifted_grids"};
  ob::ParamSet& coarse = coarse_astar_->params();
  for (const auto& [name, param] : astar_->params().getParams()) {
    if (kOwn.count(name) > 0) continue;
    const std::string value = param->getValue();
    if (coarse.getParams().at(name)->getValue() != value && !coarse.setParam(name, value)) {
      throw std::logic_error("ConnectThenRRTstar: the coarse hybrid A* refused " + name + " = " + value);
    }
  }
  coarse_astar_->setCell(kCoarseFactor * astar_->getCell());
  coarse_astar_->setStep(kCoarseFactor * astar_->getStep());
  coarse_astar_->setHeadings(std::max(1u, astar_->getHeadings() / kCoarseFactor));
  coarse_astar_->setRefinements(kCoarseRefinements);
  coarse_astar_->setObstacleHeuristic(false);
  coarse_astar_->setShiftedGrids(coarse_shifted_grids_);
}

void ConnectThenRRTstar::allocateRandomGenerators() { optimiser_->allocateSampler(); }

void ConnectThenRRTstar::becomePortfolioMember(unsigned int member) {
  if (member == 0) return;
  // With alternate heuristics the odd members take the other one: the obstacle-aware cost-to-go
  // and the Dubins length alone get through different narrow passages first.
  const unsigned int doublings = std::min(alternate_heuristics_ ? member / 2 : member, 16u);  // 1.5 · 2^16 is past the cap
  astar_->setWeight(std::min(DubinsHybridAStar::kMaxWeight, std::ldexp(astar_->getWeight(), static_cast<int>(doublings))));
  if (alternate_heuristics_ && member % 2 == 1) astar_->setObstacleHeuristic(!astar_->getObstacleHeuristic());
}

void ConnectThenRRTstar::clear() {
  ob::Planner::clear();
  connect_->clear();
  astar_->clear();
  coarse_astar_->clear();
  optimiser_->clear();
}

ob::PlannerStatus ConnectThenRRTstar::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  syncCoarseAStar();  // `astar.` parameters set after setup()
  // The caller's callback sees a decreasing sequence of costs: the first path, then RRT*'s
  // solutions only where they improve on the best so far.
  const ob::ReportIntermediateSolutionFn report = pdef_->getIntermediateSolutionCallback();
  double best = std::numeric_limits<double>::infinity();
  pdef_->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>& states, const ob::Cost cost) {
        if (!(cost.value() < best)) return;
        best = cost.value();
        if (report) report(this, states, cost);
      });
  struct Restore {
    ob::ProblemDefinition& pdef;
    const ob::ReportIntermediateSolutionFn& report;
    ~Restore() { pdef.setIntermediateSolutionCallback(report); }
  } restore{*pdef_, report};

  // Termination checks counted: the restarts' allowance is measured in them, not in seconds, so
  // an iteration-bounded run stays deterministic.
  std::uint64_t evaluations = 0;
  const ob::PlannerTerminationCondition counted([&] {
    ++evaluations;
    return ptc();
  });
  // The first path: RRT-Connect and the hybrid A* searches take turns, in slices of termination
  // checks that double each round, until one finds a path. RRT-Connect is the fastest on most
  // scenarios; hybrid A* gets through narrow passages (corridors along the domain edge) that
  // random trees reach only by luck, and its path is usually the shorter. The coarse search
  // finds wide-enough passages in a fraction of the fine one's time, or exhausts its grid soon
  // and drops out. Each search resumes where its last slice stopped, so the turns cost at
  // most a constant factor over the fastest.
  struct AStarRun {
    DubinsHybridAStar& planner;
    std::uint64_t slice_factor;
    bool live;  // false once it has exhausted its grids
    bool found = false;
  };
  std::array<AStarRun, 2> searches{AStarRun{*astar_, kAStarSliceFactor, hybrid_astar_},
                                   AStarRun{*coarse_astar_, kCoarseAStarSliceFactor, hybrid_astar_ && coarse_astar_on_}};
  std::vector<og::PathGeometric> found;
  for (std::uint64_t slice = kFirstSlice; found.empty() && !ptc; slice = std::min(2 * slice, kMaxSlice)) {
    const std::uint64_t until = evaluations + slice;
    const ob::PlannerTerminationCondition capped([&] { return counted() || evaluations > until; });
    const ob::PlannerStatus c = connect_->solve(capped);
    if (c == ob::PlannerStatus::EXACT_SOLUTION) {
      found.push_back(*connect_->lastSolutionPath());
      break;
    }
    if (c != ob::PlannerStatus::TIMEOUT) return c;  // no valid start or goal state, or no known goal type
    for (AStarRun& search : searches) {
      if (!search.live || ptc) continue;
      const std::uint64_t astar_until = evaluations + search.slice_factor * slice;
      const ob::PlannerTerminationCondition astar_capped([&] { return counted() || evaluations > astar_until; });
      const ob::PlannerStatus a = search.planner.solve(astar_capped);
      if (a == ob::PlannerStatus::EXACT_SOLUTION) {
        found.push_back(*search.planner.lastSolutionPath());
        search.found = true;
        break;
      }
      if (a != ob::PlannerStatus::TIMEOUT) search.live = false;
    }
  }
  if (found.empty()) return ob::PlannerStatus::TIMEOUT;
  // The first path is shortcut, optimised and reported at once: the searches below may take
  // the rest of a short budget.
  seedOptimiser(found, ptc);
  found.clear();
  if (ptc) return ob::PlannerStatus::EXACT_SOLUTION;
  // More paths, in other homotopy classes, for the informed RRT* to refine side by side: the
  // searches that did not find the first path get to finish, then `restarts` fresh RRT-Connect
  // searches; each is allowed kRestartFactor times the first path's effort (at least
  // kMinRestartEvaluations).
  const std::uint64_t allowance = std::max<std::uint64_t>(kMinRestartEvaluations, kRestartFactor * evaluations);
  const auto withAllowance = [&](std::uint64_t evaluations_allowed,
                                 const std::function<ob::PlannerStatus(const ob::PlannerTerminationCondition&)>& run) {
    const std::uint64_t until = evaluations + evaluations_allowed;
    return run(ob::PlannerTerminationCondition([&] { return counted() || evaluations > until; }));
  };
  for (AStarRun& search : searches) {
    if (!search.live || search.found || ptc) continue;
    if (withAllowance(allowance, [&](const auto& c) { return search.planner.solve(c); }) == ob::PlannerStatus::EXACT_SOLUTION) {
      found.push_back(*search.planner.lastSolutionPath());
    }
  }
  if (searches[0].found && astar_->getObstacleHeuristic() && !ptc) {
    // The obstacle-aware heuristic finds a first path much sooner in narrow passages, but keeps
    // clear of the zones where the shortest paths graze them, and the optimiser rarely moves a
    // path into another gap: the same search with the Dubins heuristic alone, for
    // kPlainAStarAllowanceFactor times the allowance.
    astar_->setObstacleHeuristic(false);
    if (withAllowance(kPlainAStarAllowanceFactor * allowance, [&](const auto& c) { return astar_->solve(c); }) ==
        ob::PlannerStatus::EXACT_SOLUTION) {
      found.push_back(*astar_->lastSolutionPath());
    }
    astar_->setObstacleHeuristic(true);
  }
  for (unsigned int r = 0; r < restarts_ && !ptc; ++r) {
    connect_->clear();
    if (withAllowance(allowance, [&](const auto& c) { return connect_->solve(c); }) == ob::PlannerStatus::EXACT_SOLUTION) {
      found.push_back(*connect_->lastSolutionPath());
    }
  }
  seedOptimiser(found, ptc);
  // A path of length 0 (start = goal) cannot be improved, and informed RRT*'s prolate
  // hyperspheroid is degenerate for it (OMPL throws "The transformation is not up to date").
  const ob::OptimizationObjectivePtr& objective = pdef_->getOptimizationObjective();
  const bool zero_length = objective && pdef_->hasExactSolution() &&
                           pdef_->getSolutionPath()->cost(objective).value() <= 0.0;
  if (!zero_length) optimiser_->solve(ptc);
  return ob::PlannerStatus::EXACT_SOLUTION;
}

void ConnectThenRRTstar::seedOptimiser(std::vector<og::PathGeometric>& paths, const ob::PlannerTerminationCondition& ptc) {
  const ob::OptimizationObjectivePtr& objective = pdef_->getOptimizationObjective();
  for (og::PathGeometric& path : paths) {
    if (objective) {
      shortcutPath(*si_, *objective, path, &ptc);
      if (perturbation_rounds_ > 0 && !ptc) {
        const double radius = dynamic_cast<const RobustDubinsStateSpace&>(*si_->getStateSpace()).turnRadius();
        if (perturbWaypoints(*si_, *objective, path, rng_, perturbation_rounds_, 0.5 * radius, radius, &ptc) > 0) {
          shortcutPath(*si_, *objective, path, &ptc);
        }
      }
    }
    optimiser_->seed(std::vector<const ob::State*>(path.getStates().begin(), path.getStates().end()));
    // Every path found was added to the problem definition already: add the shortened one too
    // (the problem definition keeps the cheapest) and report it (the callback filters the costs
    // that do not improve).
    if (objective) publishSolution(*this, *pdef_, std::make_shared<og::PathGeometric>(path));
  }
}

void ConnectThenRRTstar::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  connect_->getPlannerData(data);
  astar_->getPlannerData(data);
  coarse_astar_->getPlannerData(data);
  optimiser_->getPlannerData(data);
}

}  // namespace ezlift::planner
