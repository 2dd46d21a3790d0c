#include "ezlift/planner/plan.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/RandomNumbers.h>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/dubins.h"
#include "ezlift/io/input_error.h"
#include "ezlift/planner/connect_then_rrtstar.h"
#include "ezlift/planner/ompl_seed.h"
#include "ezlift/planner/planner_kind.h"
#include "ezlift/planner/problem_setup.h"
#include "ezlift/planner/robust_dubins_state_space.h"
#include "free_heading_goal.h"
#include "locally_seeded_sampler.h"
#include "run_concurrently.h"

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

namespace {

void requireValidBudget(const PlanOptions& options) {
  if (!options.iterations && !(std::isfinite(options.time_budget_s) && options.time_budget_s > 0.0)) {
    throw InputError("<argument>", "PlanOptions::time_budget_s", "the budget must be a finite number of seconds > 0");
  }
  if (options.iterations && (*options.iterations == 0 || *options.iterations > kMaxPlanIterations)) {
    throw InputError("<argument>", "PlanOptions::iterations", "must be between 1 and " + std::to_string(kMaxPlanIterations));
  }
}

// The planners that run as a portfolio (PlanOptions::threads).
bool runsOnThreads(const PlannerKindInfo& kind) {
  return kind.kind == PlannerKind::kConnectRrtStar || kind.kind == PlannerKind::kRrtConnect;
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
  if (options.threads == 0) return runsOnThreads(*kind) ? std::clamp(std::thread::hardware_concurrency(), 1u, kMaxPlanThreads) : 1;
  if (options.threads > 1 && !runsOnThreads(*kind)) {
    throw InputError("<argument>", "PlanOptions::threads",
                     "only connect-rrtstar and rrtconnect run on several threads; '" + options.planner + "' takes 1");
  }
  return options.threads;
}

std::string noGoalHeadingMessage(const geometry::CollisionChecker& checker) {
  return "no valid goal heading among " + std::to_string(kFreeHeadingGoalScan) + " evenly spaced ones (the " +
         checker.name() + " checker blocks the others)";
}

// makePlanner's errors name the command line's flags (planner_factory.h); planPath's name
// PlanOptions' fields.
ob::PlannerPtr makeOptionsPlanner(ProblemSetup& setup, const PlanOptions& options) {
  try {
    return setup.makePlanner(options.planner, options.params);
  } catch (const InputError& e) {
    if (e.field() == "--planner") throw InputError(e.file(), "PlanOptions::planner", e.reason());
    if (e.field() == "--param") throw InputError(e.file(), "PlanOptions::params", e.reason());
    throw;
  }
}

// What planPath records while the planner runs: the termination checks (see budgetCondition)
// and every solution the planner reports (time, cost, iteration; with keep_intermediate_paths
// the path). Solutions may be reported from two threads (PRM*).
struct RunRecorder {
  RunRecorder(const geometry::Scenario& s, const PlanOptions& o, PlanResult& r,
              std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now())
      : scenario(s), options(o), result(r), t0(start) {}

  void recordSolution(const std::vector<const ob::State*>& states, const ob::Cost cost) {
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

  const geometry::Scenario& scenario;
  const PlanOptions& options;
  PlanResult& result;
  const std::chrono::steady_clock::time_point t0;
  std::atomic<std::uint64_t> iteration_count{0};
  std::atomic<bool> found{false};
  std::mutex mutex;
};

// Every evaluation of the termination condition is counted (the iteration budget's unit, and
// the `iteration` of each cost sample). PRM* evaluates it from two threads: atomic.
ob::PlannerTerminationCondition budgetCondition(const PlanOptions& options, std::atomic<std::uint64_t>& iteration_count,
                                                const std::atomic<bool>& found) {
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
  return ptc;
}

// The solution of the problem definition as a path, re-checked and verified (planPath's last step).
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

// One planner of a portfolio (PlanOptions::threads > 1) with everything it records.
struct PortfolioMember {
  std::unique_ptr<ProblemSetup> setup;
  ob::PlannerPtr planner;
  PlanResult part;  // what its recorder records: first solution, cost history, paths
  std::unique_ptr<RunRecorder> run;
  ob::PlannerStatus status = ob::PlannerStatus::UNKNOWN;
};

// The length of the path acceptSolution would make of a problem definition's solution.
double solutionLength(const ob::ProblemDefinition& pdef, const geometry::Scenario& scenario) {
  std::vector<LiftedState> states;
  for (const ob::State* s : pdef.getSolutionPath()->as<og::PathGeometric>()->getStates()) {
    states.push_back(RobustDubinsStateSpace::toLifted(s));
  }
  return plannedPathThrough(states, scenario).controls.length();
}

// The members' cost histories (and paths) merged by time, each sample kept when it improves on
// every earlier one: the portfolio's anytime curve.
void mergeHistories(const std::vector<PortfolioMember>& members, PlanResult& result) {
  struct Sample {
    const CostSample* cost;
    const PlannedPath* path;
    std::size_t member;
  };
  std::vector<Sample> all;
  for (std::size_t m = 0; m < members.size(); ++m) {
    const PlanResult& part = members[m].part;
    for (std::size_t i = 0; i < part.cost_history.size(); ++i) {
      all.push_back({&part.cost_history[i], i < part.intermediate_paths.size() ? &part.intermediate_paths[i] : nullptr, m});
    }
  }
  std::stable_sort(all.begin(), all.end(), [](const Sample& a, const Sample& b) {
    return a.cost->time_s < b.cost->time_s || (a.cost->time_s == b.cost->time_s && a.member < b.member);
  });
  double best = std::numeric_limits<double>::infinity();
  for (const Sample& s : all) {
    if (!(s.cost->length < best)) continue;
    best = s.cost->length;
    result.cost_history.push_back(*s.cost);
    if (s.path) result.intermediate_paths.push_back(*s.path);
  }
}

// planPath with threads > 1 (plan.h, PlanOptions::threads): K members, each its own setup and
// planner, made and prepared here in member order (OMPL's seed sequence is drawn in that order),
// solved at once, and the cheapest path that passes acceptSolution returned (ties: lowest member).
PlanResult planPortfolio(const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
                         const PlanOptions& options, unsigned int threads) {
  std::vector<PortfolioMember> members(threads);
  members[0].setup = std::make_unique<ProblemSetup>(scenario, checker, options.motion_validation);  // validates
  seedOmplOnce(options.seed);
  PlanResult result;
  result.planner = options.planner;
  result.checker = checker.name();
  result.threads = threads;
  if (!members[0].setup->goalHasValidState()) {
    result.message = noGoalHeadingMessage(checker);
    return result;
  }
  const bool connect_rrtstar = parsePlannerKind(options.planner).kind == PlannerKind::kConnectRrtStar;
  const auto t0 = std::chrono::steady_clock::now();  // the planning time starts here, as in planPath
  std::atomic<bool> stop{false};       // a member threw: the others end
  std::atomic<bool> any_found{false};  // stop_at_first_solution under a time budget
  for (std::size_t i = 0; i < members.size(); ++i) {
    PortfolioMember& m = members[i];
    if (i > 0) m.setup = std::make_unique<ProblemSetup>(scenario, checker, options.motion_validation);
    // The seeds of the samplers a member makes while it runs (RRT-Connect's restarts), drawn here.
    useLocallySeededSamplers(*m.setup->stateSpace(),
                             static_cast<std::uint32_t>(ompl::RNG().uniformInt(0, std::numeric_limits<int>::max())));
    m.run = std::make_unique<RunRecorder>(scenario, options, m.part, t0);
    RunRecorder* run = m.run.get();
    m.setup->problemDefinition()->setIntermediateSolutionCallback(
        [run, &any_found](const ob::Planner*, const std::vector<const ob::State*>& states, const ob::Cost cost) {
          run->recordSolution(states, cost);
          any_found = true;
        });
    PlanOptions member = options;
    // Odd members look for the first path with RRT-Connect alone (the faster search on most
    // scenarios); hybrid A* draws no random numbers, so its copies would repeat member 0's.
    if (connect_rrtstar && i % 2 == 1) member.params.emplace_back("hybrid_astar", "0");
    m.planner = makeOptionsPlanner(*m.setup, member);
    m.planner->setup();
    if (auto* c = dynamic_cast<ConnectThenRRTstar*>(m.planner.get())) c->allocateRandomGenerators();
  }
  std::vector<ob::PlannerTerminationCondition> budgets;  // one each: a condition's state is not shared
  for (PortfolioMember& m : members) {
    // With iterations, every member's budget depends on itself alone (reproducible); with a time
    // budget, the first path of any member ends all under stop_at_first_solution.
    const std::atomic<bool>& found = options.iterations ? m.run->found : any_found;
    budgets.push_back(ob::plannerOrTerminationCondition(budgetCondition(options, m.run->iteration_count, found),
                                                        ob::PlannerTerminationCondition([&stop] { return stop.load(); })));
  }
  runConcurrently(members.size(), [&](std::size_t i) { members[i].status = members[i].planner->solve(budgets[i]); }, stop);
  result.planning_s = seconds(t0);

  std::vector<std::pair<double, std::size_t>> candidates;  // (length, member)
  for (std::size_t i = 0; i < members.size(); ++i) {
    const PortfolioMember& m = members[i];
    const std::uint64_t count = m.run->iteration_count.load();
    result.iterations = std::max(result.iterations, std::min<std::uint64_t>(count, options.iterations.value_or(UINT64_MAX)));
    result.state_checks += m.setup->counters().states.load();
    result.motion_checks += m.setup->counters().motions.load();
    result.piece_checks += m.setup->counters().pieces.load();
    if (m.part.first_solution_s && (!result.first_solution_s || *m.part.first_solution_s < *result.first_solution_s)) {
      result.first_solution_s = m.part.first_solution_s;
    }
    if (m.status == ob::PlannerStatus::EXACT_SOLUTION && m.setup->problemDefinition()->hasExactSolution()) {
      candidates.emplace_back(solutionLength(*m.setup->problemDefinition(), scenario), i);
    }
  }
  mergeHistories(members, result);
  if (candidates.empty()) {
    result.message = "no exact solution within the budget";
    return result;
  }
  std::sort(candidates.begin(), candidates.end());
  // The cheapest path that passes the final re-check and the verifier; if none does, the
  // cheapest candidate's rejection (as planPath's).
  std::optional<PlanResult> rejected;
  for (const auto& [length, i] : candidates) {
    PlanResult attempt = result;
    // Samples cheaper than this path came from members whose paths were rejected.
    while (!attempt.cost_history.empty() && attempt.cost_history.back().length < length - 1e-9) {
      attempt.cost_history.pop_back();
      if (attempt.intermediate_paths.size() > attempt.cost_history.size()) attempt.intermediate_paths.pop_back();
    }
    acceptSolution(*members[i].setup->problemDefinition(), scenario, checker, attempt);
    if (attempt.solved) return attempt;
    if (!rejected) rejected = std::move(attempt);
  }
  return std::move(*rejected);
}

}  // namespace

PlanResult planPath(const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
                    const PlanOptions& options) {
  requireValidBudget(options);
  const unsigned int threads = planThreads(options);
  if (threads > 1) return planPortfolio(scenario, checker, options, threads);
  ProblemSetup setup(scenario, checker, options.motion_validation);  // validates the scenario
  // After validation, before the first OMPL random generator (building the setup makes none).
  seedOmplOnce(options.seed);

  PlanResult result;
  result.planner = options.planner;
  result.checker = checker.name();
  if (!setup.goalHasValidState()) {
    // Some heading is free (requireFreeEndpoints), but too narrow a band for the scan.
    result.message = noGoalHeadingMessage(checker);
    return result;
  }

  RunRecorder run(scenario, options, result);  // the planning time starts here
  const ob::ProblemDefinitionPtr& pdef = setup.problemDefinition();
  pdef->setIntermediateSolutionCallback(
      [&run](const ob::Planner*, const std::vector<const ob::State*>& states, const ob::Cost cost) {
        run.recordSolution(states, cost);
      });
  const ob::PlannerPtr planner = makeOptionsPlanner(setup, options);
  planner->setup();
  const ob::PlannerStatus status = planner->solve(budgetCondition(options, run.iteration_count, run.found));
  result.planning_s = seconds(run.t0);
  result.iterations = std::min<std::uint64_t>(run.iteration_count.load(), options.iterations.value_or(UINT64_MAX));
  result.state_checks = setup.counters().states.load();
  result.motion_checks = setup.counters().motions.load();
  result.piece_checks = setup.counters().pieces.load();

  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
    result.message = "no exact solution within the budget";
    return result;
  }
  acceptSolution(*pdef, scenario, checker, result);
  return result;
}

}  // namespace ezlift::planner
