#include "plan_portfolio.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/util/RandomNumbers.h>

#include "ezlift/io/input_error.h"
#include "ezlift/planner/connect_then_rrtstar.h"
#include "ezlift/planner/dubins_hybrid_astar.h"
#include "ezlift/planner/ompl_seed.h"
#include "ezlift/planner/problem_setup.h"
#include "locally_seeded_sampler.h"
#include "plan_steps.h"
#include "run_concurrently.h"

namespace ezlift::planner::detail {

namespace ob = ompl::base;

namespace {

// One planner of a portfolio (PlanOptions::threads > 1) with everything it records.
struct PortfolioMember {
  std::unique_ptr<ProblemSetup> setup;
  ob::PlannerPtr planner;
  PlanResult part;  // what its recorder records: first solution, cost history, paths
  std::unique_ptr<RunRecorder> run;
  ob::PlannerStatus status = ob::PlannerStatus::UNKNOWN;
};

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

}  // namespace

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
    m.planner = makeOptionsPlanner(*m.setup, options);
    // Hybrid A* draws no random numbers: member i's differs from member 0's
    // (ConnectThenRRTstar::becomePortfolioMember; docs/planners.md, "Threads").
    if (connect_rrtstar) {
      auto* member = dynamic_cast<ConnectThenRRTstar*>(m.planner.get());
      if (member == nullptr) throw std::logic_error("planPortfolio: connect-rrtstar is not a ConnectThenRRTstar");
      member->becomePortfolioMember(static_cast<unsigned int>(i));
    }
    m.planner->setup();
    if (auto* c = dynamic_cast<ConnectThenRRTstar*>(m.planner.get())) c->allocateRandomGenerators();
  }
  std::vector<ob::PlannerTerminationCondition> budgets;  // one each: a condition's state is not shared
  for (PortfolioMember& m : members) {
    // With iterations, every member's budget depends on itself alone (reproducible); with a time
    // budget, the first path of any member ends all under stop_at_first_solution.
    const std::atomic<bool>& found = options.iterations ? m.run->found : any_found;
    budgets.push_back(ob::plannerOrTerminationCondition(budgetCondition(options, t0, m.run->iteration_count, found),
                                                        ob::PlannerTerminationCondition([&stop] { return stop.load(); })));
  }
  try {
    runConcurrently(members.size(), [&](std::size_t i) { members[i].status = members[i].planner->solve(budgets[i]); }, stop);
  } catch (const ThreadStartError& e) {  // the count is too large for this system: the option's fault, not a bug
    throw InputError("<argument>", "PlanOptions::threads",
                     "could not start thread " + std::to_string(e.index + 1) + " of " + std::to_string(threads) + " (" +
                         e.what() + "): use fewer threads");
  }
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

}  // namespace ezlift::planner::detail
