#include "ezlift/planner/plan.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <thread>

#ifdef __linux__
#include <sched.h>
#endif

#include <ompl/base/ProblemDefinition.h>

#include "ezlift/geometry/path_verifier.h"
#include "ezlift/io/input_error.h"
#include "ezlift/planner/ompl_seed.h"
#include "ezlift/planner/planner_kind.h"
#include "ezlift/planner/problem_setup.h"
#include "plan_portfolio.h"
#include "plan_steps.h"

namespace ezlift::planner {

namespace ob = ompl::base;
using geometry::ControlPath;
using detail::budgetCondition;
using detail::RunRecorder;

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

unsigned int hardwarePlanThreads() {
  unsigned int count = std::thread::hardware_concurrency();  // 0 when unknown
#ifdef __linux__
  // The CPUs this process may run on (taskset, a container's cpuset), as nproc counts them:
  // more searches than those would only share them.
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof(allowed), &allowed) == 0) {
    const int usable = CPU_COUNT(&allowed);
    if (usable > 0 && (count == 0 || static_cast<unsigned int>(usable) < count)) count = static_cast<unsigned int>(usable);
  }
#endif
  return std::clamp(count, 1u, kMaxPlanThreads);
}

namespace {

void requireValidBudget(const PlanOptions& options) {
  if (!options.iterations && !(std::isfinite(options.time_budget_s) && options.time_budget_s > 0.0)) {
    throw InputError("<argument>", "PlanOptions::time_budget_s", "the budget must be a finite number of seconds > 0");
  }
  if (options.iterations && (*options.iterations == 0 || *options.iterations > kMaxPlanIterations)) {
    throw InputError("<argument>", "PlanOptions::iterations", "must be between 1 and " + std::to_string(kMaxPlanIterations));
  }
}

// PlanOptions::threads checked and resolved (0: the hardware threads for a portfolio planner,
// else 1). An unknown planner gets 1: makePlanner names the error.
unsigned int planThreads(const PlanOptions& options) {
  if (options.threads > kMaxPlanThreads) {
    throw InputError("<argument>", "PlanOptions::threads",
                     "must be between 0 and " + std::to_string(kMaxPlanThreads) + " (0: all hardware threads)");
  }
  const PlannerKindInfo* kind = findPlannerKind(options.planner);
  if (kind == nullptr) return 1;
  if (options.threads == 0) return kind->portfolio ? hardwarePlanThreads() : 1;
  if (options.threads > 1 && !kind->portfolio) {
    throw InputError("<argument>", "PlanOptions::threads",
                     "only " + portfolioPlannerNames() + " run on several threads; '" + options.planner + "' takes 1");
  }
  return options.threads;
}










}  // namespace

PlanResult planPath(const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
                    const PlanOptions& options) {
  requireValidBudget(options);
  const unsigned int threads = planThreads(options);
  if (threads > 1) return detail::planPortfolio(scenario, checker, options, threads);
  ProblemSetup setup(scenario, checker, options.motion_validation);  // validates the scenario
  // After validation, before the first OMPL random generator (building the setup makes none).
  seedOmplOnce(options.seed);

  PlanResult result;
  result.planner = options.planner;
  result.checker = checker.name();
  if (!setup.goalHasValidState()) {
    // Some heading is free (requireFreeEndpoints), but too narrow a band for the scan.
    result.message = detail::noGoalHeadingMessage(checker);
    return result;
  }

  RunRecorder run(scenario, options, result);  // the planning time starts here
  const ob::ProblemDefinitionPtr& pdef = setup.problemDefinition();
  pdef->setIntermediateSolutionCallback(
      [&run](const ob::Planner*, const std::vector<const ob::State*>& states, const ob::Cost cost) {
        run.recordSolution(states, cost);
      });
  const ob::PlannerPtr planner = detail::makeOptionsPlanner(setup, options);
  planner->setup();
  const ob::PlannerStatus status = planner->solve(budgetCondition(options, run.t0, run.iteration_count, run.found));
  result.planning_s = detail::seconds(run.t0);
  result.iterations = std::min<std::uint64_t>(run.iteration_count.load(), options.iterations.value_or(UINT64_MAX));
  result.state_checks = setup.counters().states.load();
  result.motion_checks = setup.counters().motions.load();
  result.piece_checks = setup.counters().pieces.load();

  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
    // ABORT: the planner gave up before the budget ended (hybrid A*: every grid exhausted).
    result.message = status == ob::PlannerStatus::ABORT
                         ? "no exact solution: the planner's search was exhausted before the budget ended"
                         : "no exact solution within the budget";
    return result;
  }
  detail::acceptSolution(*pdef, scenario, checker, result);
  return result;
}

}  // namespace ezlift::planner
