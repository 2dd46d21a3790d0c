#include "plan_steps.h"

#include <algorithm>
#include <cmath>

#include <ompl/geometric/PathGeometric.h>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/dubins.h"
#include "ezlift/io/input_error.h"
#include "ezlift/planner/robust_dubins_state_space.h"
#include "free_heading_goal.h"

namespace ezlift::planner::detail {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using geometry::LiftedState;

namespace {

std::vector<LiftedState> toLifted(const std::vector<const ob::State*>& states) {
  std::vector<LiftedState> out;
  out.reserve(states.size());
  for (const auto* s : states) out.push_back(RobustDubinsStateSpace::toLifted(s));
  return out;
}

}  // namespace

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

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

std::string noGoalHeadingMessage(const geometry::CollisionChecker& checker) {
  return "no valid goal heading among " + std::to_string(kFreeHeadingGoalScan) + " evenly spaced ones (the " +
         checker.name() + " checker blocks the others)";
}

ob::PlannerPtr makeOptionsPlanner(ProblemSetup& setup, const PlanOptions& options) {
  try {
    return setup.makePlanner(options.planner, options.params);
  } catch (const InputError& e) {
    if (e.field() == "--planner") throw InputError(e.file(), "PlanOptions::planner", e.reason());
    if (e.field() == "--param") throw InputError(e.file(), "PlanOptions::params", e.reason());
    throw;
  }
}

void RunRecorder::recordSolution(const std::vector<const ob::State*>& states, const ob::Cost cost) {
  std::lock_guard<std::mutex> lock(mutex);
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
}
ob::PlannerTerminationCondition budgetCondition(const PlanOptions& options, std::chrono::steady_clock::time_point start,
                                                std::atomic<std::uint64_t>& iteration_count, const std::atomic<bool>& found) {
  ob::PlannerTerminationCondition ptc = ob::plannerNonTerminatingCondition();
  if (options.iterations) {
    const std::uint64_t limit = *options.iterations;
    ptc = ob::PlannerTerminationCondition([&iteration_count, limit] { return ++iteration_count > limit; });
  } else {
    // Budgets are at most 1e6 s (validated), far inside steady_clock's range.
    const auto deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(options.time_budget_s));
    ptc = ob::PlannerTerminationCondition([&iteration_count, deadline] {
      ++iteration_count;
      return std::chrono::steady_clock::now() >= deadline;
    });
  }
  if (options.stop_at_first_solution) {
    ptc = ob::plannerOrTerminationCondition(ptc, ob::PlannerTerminationCondition([&found] { return found.load(); }));
  }
  return ptc;
}

void acceptSolution(const ob::ProblemDefinition& pdef, const geometry::Scenario& scenario,
                    const geometry::CollisionChecker& checker, PlanResult& result) {
  auto* geometric = pdef.getSolutionPath()->as<og::PathGeometric>();
  std::vector<LiftedState> states;
  for (const ob::State* s : geometric->getStates()) states.push_back(RobustDubinsStateSpace::toLifted(s));
  PlannedPath planned = plannedPathThrough(states, scenario);
  result.piece_checks += planned.pieces.size();
  const std::string rejected = checkPlannedPath(planned, scenario, checker, &result.verification);
  result.path = std::move(planned.controls);  // when rejected: kept for diagnosis
  result.path_pieces = std::move(planned.pieces);
  if (!rejected.empty()) {
    result.message = rejected;
    return;
  }
  result.length = result.path.length();
  result.solved = true;
  if (!result.first_solution_s) result.first_solution_s = result.planning_s;
  if (result.cost_history.empty() || std::abs(result.cost_history.back().length - result.length) > 1e-9) {
    result.cost_history.push_back({result.planning_s, result.length, result.iterations});
  }
}

double solutionLength(const ob::ProblemDefinition& pdef, const geometry::Scenario& scenario) {
  std::vector<LiftedState> states;
  for (const ob::State* s : pdef.getSolutionPath()->as<og::PathGeometric>()->getStates()) {
    states.push_back(RobustDubinsStateSpace::toLifted(s));
  }
  return plannedPathThrough(states, scenario).controls.length();
}

}  // namespace ezlift::planner::detail
