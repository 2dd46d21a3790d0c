#include "ezlift/planner/plan.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/dubins.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/planner/dubins_motion_validator.h"
#include "dubins_nearest_neighbors.h"
#include "free_heading_goal.h"
#include "planar_heuristic_path_length.h"
#include "ezlift/planner/robust_dubins_state_space.h"
#include "ezlift/planner/zone_validity_checker.h"

namespace ezlift::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using geometry::ControlPath;
using geometry::LiftedState;

namespace {

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::vector<LiftedState> toLifted(const std::vector<const ob::State*>& states) {
  std::vector<LiftedState> out;
  out.reserve(states.size());
  for (const auto* s : states) out.push_back(RobustDubinsStateSpace::toLifted(s));
  return out;
}

// The forward Dubins pieces through `states` (start → goal, as the planner gave them), each
// edge's pieces from that edge's exact start state, as the motion validator checked them,
// completed with the exact start when the planner left it out and an exact connection to the
// goal when the last state is not exactly on it (OMPL's goal test has a tolerance; RRT*'s
// intermediate solutions leave out both end states).
PlannedPath plannedPathThrough(std::vector<LiftedState> states, const geometry::Scenario& scenario) {
  const double radius = scenario.vehicle.turn_radius;
  const auto same_position = [](const LiftedState& a, const LiftedState& b) { return a.x == b.x && a.y == b.y; };
  if (states.empty() || !same_position(states.front(), scenario.start)) {
    states.insert(states.begin(), scenario.start);
  }
  states.front() = scenario.start;  // exact, heading included
  PlannedPath planned;
  for (std::size_t i = 1; i < states.size(); ++i) {
    for (const auto& p : geometry::shortestDubinsPath(states[i - 1], states[i], radius).pieces()) {
      planned.pieces.push_back(p);
    }
  }
  const LiftedState last = states.back();
  const bool at_goal = last.x == scenario.goal.position.x() && last.y == scenario.goal.position.y() &&
                       (!scenario.goal.heading || geometry::angleDifference(last.psi, *scenario.goal.heading) == 0.0);
  if (!at_goal) {
    const geometry::DubinsPath tail = scenario.goal.heading
                                          ? geometry::shortestDubinsPath(last, scenario.goal.state(), radius)
                                          : geometry::shortestDubinsPathToPoint(last, scenario.goal.position, radius);
    for (const auto& p : tail.pieces()) planned.pieces.push_back(p);
  }
  planned.controls.start = scenario.start;
  planned.controls.turn_radius = radius;
  planned.controls.append(planned.pieces);
  return planned;
}

}  // namespace

void requireFreeEndpoints(const geometry::Scenario& scenario, const std::string& source_name) {
  for (std::size_t i = 0; i < scenario.zones.size(); ++i) {
    const auto& z = scenario.zones[i];
    if (z.contains(scenario.start)) {
      throw InputError(source_name, "start", "the start state lies inside engagement zone " + std::to_string(i));
    }
    if (scenario.goal.heading) {
      if (z.contains(scenario.goal.state())) {
        throw InputError(source_name, "goal", "the goal state lies inside engagement zone " + std::to_string(i));
      }
    } else {
      // Free heading: some heading is free iff d > min over headings of ρ = minRange().
      const double d = (scenario.goal.position - z.center()).norm();
      if (d <= z.range().minRange()) {
        throw InputError(source_name, "goal",
                         "the goal position is threatened by engagement zone " + std::to_string(i) + " at every heading");
      }
    }
  }
}

namespace {

// Every piece in its own (forward) direction with the planner's checker: whatever the planner
// did (PRM* connects in one direction and travels either), no edge goes unchecked. Then the
// independent verifier on the control sequence.
std::string recheckPiecesAndVerify(const std::vector<geometry::MotionPiece>& pieces, const ControlPath& controls,
                                   const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
                                   geometry::VerificationReport* report) {
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const geometry::CollisionResult r = checker.checkPiece(pieces[i]);
    if (!r.free) {
      return "the planner's path failed the forward re-check of its piece " + std::to_string(i) + " (" +
             (r.reason == geometry::CollisionResult::Reason::kDomain ? std::string("leaves the domain")
                                                                     : "zone " + std::to_string(r.zone)) +
             " at s = " + std::to_string(r.arc_length) + ")";
    }
  }
  geometry::VerificationReport verification = geometry::verifyPath(controls, scenario);
  const bool valid = verification.valid;
  std::string problem = valid ? "" : "the planner's path failed verification: " + verification.problems.front();
  if (report) *report = std::move(verification);
  return problem;
}

}  // namespace

std::string checkPlannedPath(const PlannedPath& path, const geometry::Scenario& scenario,
                             const geometry::CollisionChecker& checker, geometry::VerificationReport* report) {
  return recheckPiecesAndVerify(path.pieces, path.controls, scenario, checker, report);
}

std::string checkPlannedPath(const ControlPath& path, const geometry::Scenario& scenario,
                             const geometry::CollisionChecker& checker, geometry::VerificationReport* report) {
  return recheckPiecesAndVerify(path.pieces(), path, scenario, checker, report);
}

PlanResult planPath(const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
                    const PlanOptions& options) {
  if (!options.iterations && !(std::isfinite(options.time_budget_s) && options.time_budget_s > 0.0)) {
    throw InputError("<argument>", "--time", "the budget must be a finite number of seconds > 0");
  }
  if (options.iterations && (*options.iterations == 0 || *options.iterations > kMaxPlanIterations)) {
    throw InputError("<argument>", "--iterations", "must be between 1 and " + std::to_string(kMaxPlanIterations));
  }
  requireFreeEndpoints(scenario, "<scenario>");
  // The checker may be more conservative than the zones (a mesh with a large max_error): a start
  // or goal it calls blocked would only make the planner fail with OMPL's multi-line errors.
  if (!checker.checkState(scenario.start).free) {
    throw InputError("<scenario>", "start", "the " + checker.name() + " checker reports the start state in collision");
  }
  if (scenario.goal.heading && !checker.checkState(scenario.goal.state()).free) {
    throw InputError("<scenario>", "goal", "the " + checker.name() + " checker reports the goal state in collision");
  }

  geometry::validateScenario(scenario, "<scenario>");  // a hand-built scenario: R, domain, zones
  // OMPL takes its seed once per process, before its first generator exists; later calls
  // would only print an error.
  static std::once_flag seeded;
  std::call_once(seeded, [&] { ompl::RNG::setSeed(options.seed); });

  PlanResult result;
  result.planner = options.planner;
  result.checker = checker.name();
  const double radius = scenario.vehicle.turn_radius;

  auto space = std::make_shared<RobustDubinsStateSpace>(radius);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, scenario.domain.x_min);
  bounds.setHigh(0, scenario.domain.x_max);
  bounds.setLow(1, scenario.domain.y_min);
  bounds.setHigh(1, scenario.domain.y_max);
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  auto counters = std::make_shared<CheckCounters>();
  si->setStateValidityChecker(std::make_shared<ZoneValidityChecker>(si, checker, counters));
  if (options.motion_validation == MotionValidation::kPieces) {
    si->setMotionValidator(std::make_shared<DubinsMotionValidator>(si, checker, counters));
  } else {
    si->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si));
  }
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space), goal(space);
  RobustDubinsStateSpace::fromLifted(scenario.start, start.get());
  pdef->addStartState(start);
  if (scenario.goal.heading) {
    RobustDubinsStateSpace::fromLifted(scenario.goal.state(), goal.get());
    auto g = std::make_shared<ob::GoalState>(si);
    g->setState(goal);
    g->setThreshold(1e-9);
    pdef->setGoal(g);
  } else {
    auto g = std::make_shared<FreeHeadingGoal>(si, scenario.goal.position);
    if (g->maxSampleCount() == 0) {
      // Some heading is free (requireFreeEndpoints), but too narrow a band for the scan; no
      // planner is run on a goal with no valid state (FMT* would crash on it).
      result.message = "no valid goal heading among " + std::to_string(kFreeHeadingGoalScan) +
                       " evenly spaced ones (the " + checker.name() + " checker blocks the others)";
      return result;
    }
    pdef->setGoal(g);
  }
  if (needsPlanarCostHeuristic(options.planner)) {
    pdef->setOptimizationObjective(std::make_shared<PlanarHeuristicPathLength>(si, scenario.goal.position));
  } else {
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  }

  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<std::uint64_t> iteration_count{0};
  std::atomic<bool> found{false};
  std::mutex history_mutex;
  pdef->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>& states, const ob::Cost cost) {
        std::lock_guard<std::mutex> lock(history_mutex);
        const double t = seconds(t0);
        if (!result.first_solution_s) result.first_solution_s = t;
        found = true;
        result.cost_history.push_back({t, cost.value(), iteration_count.load()});
        if (options.keep_intermediate_paths) {
          // Planners hand over the states start → goal or (RRT*) goal → start.
          std::vector<LiftedState> lifted = toLifted(states);
          const auto to_start = [&](const LiftedState& q) { return std::hypot(q.x - scenario.start.x, q.y - scenario.start.y); };
          if (lifted.size() > 1 && to_start(lifted.back()) < to_start(lifted.front())) {
            std::reverse(lifted.begin(), lifted.end());
          }
          result.intermediate_paths.push_back(plannedPathThrough(lifted, scenario));
        }
      });

  ob::PlannerPtr planner = makePlanner(options.planner, si, options.params);
  planner->setProblemDefinition(pdef);
  // Tree planners: exact neighbour queries pruned by the planar lower bound of the Dubins length
  // (OMPL's default re-solves O(n log k) Dubins paths per query on this non-metric space).
  NearestNeighborGrid& grid = NearestNeighborGrid::forThisThread();
  grid = {scenario.domain.x_min, scenario.domain.y_min, scenario.domain.x_max, scenario.domain.y_max,
          std::max(scenario.domain.width(), scenario.domain.height()) / 24.0, radius * (1.0 - 1e-9)};
  // (ezlift's rrtconnect, DubinsRRTConnect, builds its own exact structures from the grid.)
  if (auto* rrtstar = dynamic_cast<og::RRTstar*>(planner.get())) {
    rrtstar->setNearestNeighbors<DubinsNearestNeighbors>();
  }
  planner->setup();

  // Every evaluation of the termination condition is counted (the iteration budget's unit, and
  // the `iteration` of each cost sample). PRM* evaluates it from two threads: atomic.
  ob::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(options.time_budget_s);
  if (options.iterations) {
    const std::uint64_t limit = *options.iterations;
    ptc = ob::PlannerTerminationCondition([&iteration_count, limit] { return ++iteration_count > limit; });
  } else {
    ptc = ob::PlannerTerminationCondition([&iteration_count, timed = ptc] {
      ++iteration_count;
      return timed.eval();
    });
  }
  if (options.stop_at_first_solution) {
    ptc = ob::plannerOrTerminationCondition(ptc, ob::PlannerTerminationCondition([&found] { return found.load(); }));
  }
  const ob::PlannerStatus status = planner->solve(ptc);
  result.planning_s = seconds(t0);
  result.iterations = std::min<std::uint64_t>(iteration_count.load(), options.iterations.value_or(UINT64_MAX));
  result.state_checks = counters->states.load();
  result.motion_checks = counters->motions.load();
  result.piece_checks = counters->pieces.load();

  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
    result.message = "no exact solution within the budget";
    return result;
  }
  auto* geometric = pdef->getSolutionPath()->as<og::PathGeometric>();
  std::vector<LiftedState> states;
  for (const ob::State* s : geometric->getStates()) states.push_back(RobustDubinsStateSpace::toLifted(s));
  PlannedPath planned = plannedPathThrough(states, scenario);
  result.piece_checks += planned.pieces.size();
  const std::string rejected = checkPlannedPath(planned, scenario, checker, &result.verification);
  result.path = std::move(planned.controls);  // when rejected: kept for diagnosis
  result.path_pieces = std::move(planned.pieces);
  if (!rejected.empty()) {
    result.message = rejected;
    return result;
  }
  result.length = result.path.length();
  result.solved = true;
  if (!result.first_solution_s) result.first_solution_s = result.planning_s;
  if (result.cost_history.empty() || std::abs(result.cost_history.back().length - result.length) > 1e-9) {
    result.cost_history.push_back({result.planning_s, result.length, result.iterations});
  }
  return result;
}

}  // namespace ezlift::planner
