#pragma once
// Internal to ezlift::planner: the steps planPath (plan.cpp) and the portfolio of several
// searches (plan_portfolio.cpp) are made of. Not installed.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>

#include "ezlift/geometry/collision_checker.h"
#include "ezlift/geometry/lifted_state.h"
#include "ezlift/geometry/scenario.h"
#include "ezlift/planner/plan.h"
#include "ezlift/planner/planned_path.h"
#include "ezlift/planner/problem_setup.h"

namespace ezlift::planner::detail {

/// Seconds since `since` (steady clock).
double seconds(std::chrono::steady_clock::time_point since);

/// The forward Dubins pieces through `states` (start → goal, as the planner gave them), each
/// edge's pieces from that edge's exact start state, as the motion validator checked them,
/// completed with the exact start when the planner left it out and an exact connection to the
/// goal when the last state is not exactly on it (OMPL's goal test has a tolerance; RRT*'s
/// intermediate solutions leave out both end states).
PlannedPath plannedPathThrough(std::vector<geometry::LiftedState> states, const geometry::Scenario& scenario);

/// planPath's message when the free-heading scan found no valid goal heading.
std::string noGoalHeadingMessage(const geometry::CollisionChecker& checker);

/// setup.makePlanner(options.planner, options.params), its errors renamed from the command
/// line's flags (planner_factory.h) to PlanOptions' fields.
ompl::base::PlannerPtr makeOptionsPlanner(ProblemSetup& setup, const PlanOptions& options);

/// What planPath records while the planner runs: the termination checks (see budgetCondition)
/// and every solution the planner reports (time, cost, iteration; with keep_intermediate_paths
/// the path). Solutions may be reported from two threads (PRM*).
struct RunRecorder {
  RunRecorder(const geometry::Scenario& s, const PlanOptions& o, PlanResult& r,
              std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now())
      : scenario(s), options(o), result(r), t0(start) {}

  /// Records one reported solution (thread-safe).
  void recordSolution(const std::vector<const ompl::base::State*>& states, ompl::base::Cost cost);

  const geometry::Scenario& scenario;
  const PlanOptions& options;
  PlanResult& result;
  const std::chrono::steady_clock::time_point t0;
  std::atomic<std::uint64_t> iteration_count{0};
  std::atomic<bool> found{false};
  std::mutex mutex;
};

/// The budget of `options` as a termination condition. A time budget ends at `start` +
/// time_budget_s (the planning time's start: what a portfolio spends making its members counts
/// against the budget). Every evaluation is counted in `iteration_count` (the iteration budget's
/// unit, and the `iteration` of each cost sample; PRM* evaluates it from two threads: atomic);
/// with stop_at_first_solution it also ends once `found` is set. Both references must outlive
/// the condition.
ompl::base::PlannerTerminationCondition budgetCondition(const PlanOptions& options,
                                                        std::chrono::steady_clock::time_point start,
                                                        std::atomic<std::uint64_t>& iteration_count,
                                                        const std::atomic<bool>& found);

/// The solution of `pdef` as a path, re-checked and verified (checkPlannedPath) into `result`:
/// solved, length and path, or the rejection in `message` (the path kept for diagnosis).
void acceptSolution(const ompl::base::ProblemDefinition& pdef, const geometry::Scenario& scenario,
                    const geometry::CollisionChecker& checker, PlanResult& result);

/// The length of the path acceptSolution would make of `pdef`'s solution.
double solutionLength(const ompl::base::ProblemDefinition& pdef, const geometry::Scenario& scenario);

}  // namespace ezlift::planner::detail
