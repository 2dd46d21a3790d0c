#pragma once
/// \file monte_carlo_trial.h
/// One trial of a Monte Carlo study (one planner variant with one checker on one scenario), the
/// feasibility reference run of a scenario, their records (one JSON line each) and how they run.
///
/// A trial line (DIR/trials.jsonl) and a filter line (DIR/filter.jsonl) hold the fields of
/// TrialRecord and FilterRecord under the same names; examples and the full meaning of each
/// field: docs/montecarlo.md, "Record lines". `budgets` is keyed by each budget as written, in
/// protocol order; a budget's length (LU) is that of the best path found within it that passed
/// the forward re-check and the independent verifier (null when none).
///
/// Errors and threads: the line parsers throw ezlift::InputError; runFilter and runTrial plan
/// in this process (reproducible only as its first plan, see runTrial) and may be called from
/// several threads on different trials; the rest is pure.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ezlift/geometry/scenario.h"
#include "ezlift/study/monte_carlo_protocol.h"
#include "ezlift/planner/plan.h"

namespace ezlift::study {

/// A budget's result within a trial.
struct BudgetOutcome {
  bool solved = false;           ///< an accepted path was found within the budget
  std::optional<double> length;  ///< LU, set iff solved
};

/// A trial line (field meanings: docs/montecarlo.md, "Record lines").
struct TrialRecord {
  TrialKey key;                     ///< zones, scenario, planner, checker, threads ("threads" only when != 1)
  std::uint64_t scenario_seed = 0;  ///< generator seed
  std::uint32_t seed = 1;           ///< OMPL seed
  bool feasible = true;             ///< the scenario's filter verdict
  bool planned = true;              ///< false for infeasible scenarios (Feasibility::kReference)
  /// (budget key, outcome), in protocol order.
  std::vector<std::pair<std::string, BudgetOutcome>> budgets;
  std::optional<double> first_solution_s;  ///< s, null when nothing was found
  std::optional<std::uint64_t> first_solution_iterations;  ///< iterations to the first solution
  std::uint64_t checks = 0;   ///< state + motion + piece checks
  bool verified = false;      ///< the final path passed the re-check and the verifier
  int rejected_paths = 0;     ///< improving solutions that failed them
  double planning_s = 0.0;  ///< total over the trial's runs
  int runs = 0;             ///< planner runs (1, or one per budget for planners without the prefix property)
  std::optional<double> reference_length;  ///< the length of the reference run's (first) solution (LU)
  std::string message;  ///< why not solved (planner::planPath's message)
  std::string error;    ///< non-empty only when the trial's process failed
};

/// A filter line: the feasibility verdict of one scenario.
struct FilterRecord {
  int zones = 0;                    ///< N
  int scenario = 0;                 ///< k, 0-based
  std::uint64_t scenario_seed = 0;  ///< generator seed
  std::uint32_t seed = 1;           ///< OMPL seed
  bool feasible = false;            ///< the reference run found a verified path
  std::optional<double> length;     ///< LU, that path's length
  double planning_s = 0.0;          ///< s of planning
  std::string planner;              ///< the reference planner
  std::string budget;               ///< the reference budget as written
  std::string error;                ///< non-empty only when the run's process failed
};

/// One JSON line (no newline) and its strict parser; the parser throws InputError(source,
/// field, reason) for malformed lines.
std::string trialToJsonLine(const TrialRecord& record);
/// Parses a trial line (see trialToJsonLine).
TrialRecord trialFromJsonLine(const std::string& line, const std::string& source);
/// A filter line (no newline).
std::string filterToJsonLine(const FilterRecord& record);
/// Parses a filter line (see filterToJsonLine).
FilterRecord filterFromJsonLine(const std::string& line, const std::string& source);
/// The key string of a trial line / filter line ("N/k/planner/checker", "N/k").
std::string filterKeyString(int zones, int scenario);

/// The best accepted (checkPlannedPath) solution reached within each budget of an anytime run,
/// for every budget <= the run's own: the run's improving solutions (keep_intermediate_paths)
/// and its final path are candidates; a candidate counts for budget b when it was reported at
/// time_s <= b (seconds) or iteration <= b (iterations). Candidates are checked lazily (the
/// newest within a budget first). `rejected` (optional) receives the number of candidates
/// checked and rejected. Budgets larger than the run's are returned unsolved.
std::vector<BudgetOutcome> bestAcceptedByBudget(const planner::PlanResult& result, const geometry::Scenario& scenario,
                                                const geometry::CollisionChecker& checker,
                                                const std::vector<Budget>& budgets, BudgetUnit unit,
                                                double run_budget, int* rejected = nullptr);

/// The PlanOptions of a study run: planner variant, budget value in the protocol's unit, seed,
/// intermediate paths kept, `threads` (PlanOptions::threads, the trial's thread count).
planner::PlanOptions studyPlanOptions(const MonteCarloProtocol& protocol, const PlannerVariant& variant, double budget,
                             std::uint32_t seed, unsigned int threads = 1);

/// Runs the feasibility reference run of a scenario in this process: the filter planner with
/// the analytic checker and sound motion checks, ended at its first accepted solution (a
/// scenario is feasible when one is found within the filter budget; an anytime planner need not
/// spend the rest of the budget to decide that).
FilterRecord runFilter(const MonteCarloProtocol& protocol, const ScenarioRef& scenario);

/// Runs a scenario's trial in this process: one anytime run at the largest of
/// `budget_indices`' budgets (indices into protocol.budgets; empty = all), giving the result of
/// each of those budgets. Determinism: OMPL seeds its generators once per process, so only the
/// first plan of a process reproduces its seed; the study runs every trial in its own process.
TrialRecord runTrial(const MonteCarloProtocol& protocol, const TrialKey& key, const std::vector<std::size_t>& budget_indices = {});

/// The trial line of an infeasible scenario (planned = false, nothing solved).
TrialRecord infeasibleTrial(const MonteCarloProtocol& protocol, const TrialKey& key);
/// A trial whose process failed: nothing solved, `error` set.
TrialRecord failedTrial(const MonteCarloProtocol& protocol, const TrialKey& key, const std::string& error);
/// Combines the per-budget runs of one trial (planners without the prefix property): each
/// budget's outcome from the run that owned it; checks, planning time, rejected paths and runs
/// summed; first solution and `verified` from the run of the largest budget.
TrialRecord combineRuns(const MonteCarloProtocol& protocol, const std::vector<TrialRecord>& runs);

}  // namespace ezlift::study
