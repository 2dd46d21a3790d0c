#pragma once
/// \file monte_carlo_summary.h
/// The paper-style summary of a Monte Carlo study: per (N, planner, checker, budget) the success
/// rate over feasible scenarios and the mean path length of the solved ones with a 95 %
/// confidence interval, beside the ranges Wolek et al. (2024, Section 4) report; as a text
/// table, a CSV and OMPL benchmark logs (for `ompl_benchmark_statistics` / Planner Arena).
///
/// Statistics: success rate = solved / feasible trials present (a trial whose process failed
/// counts as unsolved), where a scenario is feasible when the reference run solved it or, under
/// Feasibility::kAnySolved, any trial solved it at any budget; mean length over the solved trials; the 95 % interval is
/// mean ± t(0.975, n − 1) · s / √n with the sample standard deviation s (n − 1 in the
/// denominator) and Student's t quantile (studentT975), absent for n < 2.
///
/// Errors and threads: pure functions of the records given (no I/O); safe to call from any
/// number of threads.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ezlift/study/monte_carlo_protocol.h"
#include "ezlift/study/monte_carlo_trial.h"

namespace ezlift::study {

/// One line of the summary: one (N, planner, checker, threads, budget).
struct SummaryRow {
  int zones = 0;         ///< N
  std::string planner;   ///< planner variant as written
  std::string checker;   ///< "analytic" or "mesh"
  unsigned int threads = 1;  ///< the trials' thread count (PlanOptions::threads)
  Budget budget;         ///< the budget
  std::size_t feasible = 0;  ///< feasible trials present
  std::size_t solved = 0;    ///< of them solved within the budget
  std::size_t failed = 0;    ///< trials whose process failed (counted unsolved)
  std::optional<double> success_rate;  ///< solved / feasible, absent when feasible = 0
  std::optional<double> mean_length;   ///< LU
  std::optional<double> sd_length;     ///< LU, n >= 2
  std::optional<double> ci95_half_width;  ///< LU, n >= 2
  std::optional<double> mean_first_solution_s;  ///< over the feasible trials that found a path
  /// Mean planning time actually spent within the budget (s) over the feasible trials:
  /// min(planning_s, budget) for second budgets (a planner may stop early), the whole run's
  /// planning_s for iteration budgets. Absent without feasible trials.
  std::optional<double> mean_time_spent_s;
  /// Collision checks (state + motion + piece) per second of planning over the feasible trials
  /// (whole runs: the same for every budget of a configuration); absent without planning time.
  std::optional<double> checks_per_second;
  /// First-path time (s, or iterations' seconds as recorded) over the feasible trials at the
  /// nearest rank, a trial that found no path counting as +∞ (so p99 is finite only when at
  /// least 99 % found one): the tail. The same for every budget of a configuration; absent
  /// without feasible trials.
  std::optional<double> first_solution_p50_s;  ///< s, median
  std::optional<double> first_solution_p99_s;  ///< s, 99th percentile
  std::optional<double> first_solution_max_s;  ///< s, the slowest
  /// Mean over the solved trials of length / best − 1, where best is the scenario's shortest
  /// length anywhere in the records (any configuration, any budget, the reference run): how far
  /// this budget is from the best the study found. Absent without solved trials.
  std::optional<double> mean_excess_over_best;
};

/// A trial of the tail: a feasible trial with one of the latest first paths (or none).
struct SlowTrial {
  int zones = 0;                    ///< N
  int scenario = 0;                 ///< k
  std::uint64_t scenario_seed = 0;  ///< `ezlift generate --zones N --seed scenario_seed` rebuilds it
  std::string planner;              ///< variant as written
  std::string checker;              ///< "analytic" or "mesh"
  unsigned int threads = 1;         ///< PlanOptions::threads
  std::optional<double> first_solution_s;  ///< absent: no path within the largest budget
};

/// How many trials StudySummary::slowest lists.
inline constexpr std::size_t kSlowestTrials = 10;

/// Feasibility verdicts for one N.
struct ZoneCountSummary {
  int zones = 0;                      ///< N
  std::size_t scenarios_decided = 0;  ///< filter verdicts present
  std::size_t infeasible = 0;         ///< of them infeasible
};

/// The whole summary of a study.
struct StudySummary {
  MonteCarloProtocol protocol;  ///< the study's protocol
  std::vector<ZoneCountSummary> per_zone_count;  ///< protocol order
  std::vector<SummaryRow> rows;  ///< N, planner, checker as listed; budgets in increasing value
  std::size_t trials_present = 0;   ///< trial records summarised
  std::size_t trials_expected = 0;  ///< trials of the protocol's shard (the whole protocol for shard 0/1)
  /// The kSlowestTrials feasible trials with the latest first path, those that found none first
  /// (then by N, scenario and configuration, so the list is deterministic).
  std::vector<SlowTrial> slowest;
};

/// The planner column of the table, CSV and OMPL logs: the variant as written, with ":tK"
/// appended for thread count K != 1 ("rrtconnect:t2"), so studies with threads [1] read as before.
std::string configurationLabel(const std::string& planner, unsigned int threads);

/// Student's t quantile t(0.975, dof), dof >= 1 (table to 30, Cornish–Fisher expansion beyond;
/// |error| < 1e-4).
double studentT975(std::size_t dof);

/// Summarises the records of a study (see the statistics above). Pure. The records are taken as
/// they are: give it checked ones (readStudyRecords / parseStudyRecords, which refuse duplicates,
/// records outside the protocol and impossible values). `shard`: the directory's shard, whose
/// trials are the expected ones (trials_expected).
StudySummary summarizeStudy(const MonteCarloProtocol& protocol, const std::vector<TrialRecord>& trials,
                            const std::vector<FilterRecord>& filters, const Shard& shard = {});

/// The success rates the paper reports (its text; lengths are only plotted), one line.
std::string paperReferenceText();
/// The paper's success range for the table's "paper" column.
std::string paperSuccessColumn(const SummaryRow& row);

/// The table people read (fixed-width text, one block per N).
std::string summaryTable(const StudySummary& summary);
/// One CSV line per row with a header line.
std::string summaryCsv(const StudySummary& summary);
/// OMPL benchmark logs, one per (N, budget): (file name, contents). Planners are named
/// "PLANNER_CHECKER"; runs are the feasible trials; properties: time (the budget in seconds, or
/// the run's time for iteration budgets), solved, best cost, first solution time, scenario, checks.
std::vector<std::pair<std::string, std::string>> omplBenchmarkLogs(const StudySummary& summary,
                                                                   const std::vector<TrialRecord>& trials,
                                                                   const std::string& hostname);

}  // namespace ezlift::study
