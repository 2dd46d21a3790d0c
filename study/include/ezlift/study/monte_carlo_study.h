#pragma once
/// \file monte_carlo_study.h
/// Running a Monte Carlo study into a directory, resumably, on K local processes, as one shard of
/// n; merging shard directories.
///
/// The directory (docs/montecarlo.md, "Results that are never lost"): protocol.json (protocol
/// and shard; a run or merge with another is refused naming the first differing field),
/// filter.jsonl (feasibility verdicts), trials.jsonl (one line per finished trial, appended
/// durably) and lock (flock'ed by the run or merge using the directory; a second one is refused
/// at once). Resuming checks every record against the protocol (monte_carlo_records.h), skips
/// the finished trials and drops a partial last line: a killed run loses at most the trials in
/// flight. Units run through a WorkExecutor; childProcessExecutor runs each in a fresh process
/// (`ezlift montecarlo worker DIR UNIT`, child_process.h) whose last stdout line is its record.
///
/// Errors and threads: bad directories and records throw ezlift::InputError (file, field,
/// reason); runStudy runs `jobs` worker threads itself and must not be called twice at once on
/// one directory (DirectoryLock refuses the second); the other functions are thread-safe.

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "ezlift/study/monte_carlo_protocol.h"
#include "ezlift/study/monte_carlo_records.h"
#include "ezlift/study/monte_carlo_trial.h"

namespace ezlift::study {

/// One unit of work: a scenario's filter run, or a trial (for the budgets at `budget_indices`;
/// empty = all).
struct WorkUnit {
  /// A scenario's feasibility filter run, or a trial.
  enum class Kind { kFilter, kTrial } kind = Kind::kFilter;  ///< which of the two
  int zones = 0;         ///< N
  int scenario = 0;      ///< k, 0-based
  std::string planner;   ///< trials: planner variant as written
  std::string checker;   ///< trials: "analytic" or "mesh"
  std::vector<std::size_t> budget_indices;  ///< trials: indices into protocol.budgets; empty = all
  unsigned int threads = 1;  ///< trials: thread count (PlanOptions::threads)
};
/// "filter N k" / "trial N k PLANNER CHECKER all|i,j,... [tK]" (tK when threads K != 1) and
/// back (InputError on bad text).
std::string workUnitToString(const WorkUnit& unit);
/// Parses workUnitToString's output.
WorkUnit workUnitFromString(const std::string& text);

/// Runs a unit in this process and returns its JSON line (FilterRecord or TrialRecord).
std::string runWorkUnit(const MonteCarloProtocol& protocol, const WorkUnit& unit);

/// Runs a unit somewhere and returns its JSON line; throws std::runtime_error when the unit
/// failed (the study then records the failure).
using WorkExecutor = std::function<std::string(const WorkUnit&)>;
/// Runs each unit as `program prefix_args... UNIT` in a child process, reading the line from its
/// stdout.
WorkExecutor childProcessExecutor(const std::string& program, const std::vector<std::string>& prefix_args);
/// Runs each unit in this process (reproducible only for the first plan of a process; tests).
WorkExecutor inProcessExecutor(const MonteCarloProtocol& protocol);

/// Where and how runStudy runs.
struct StudyOptions {
  std::string dir;            ///< created when missing (its parent must exist)
  int jobs = 1;               ///< units run at once, 1..256
  Shard shard;                ///< the slice of the study to run (default: all of it)
  WorkExecutor executor;      ///< required
  std::ostream* progress = nullptr;  ///< progress lines (stderr); null: none
  bool progress_is_terminal = false; ///< rewrite one line in place (carriage return); else a plain line every progress_interval_s
  double progress_interval_s = 30.0;  ///< s between plain progress lines
  /// Run only the feasibility filter's reference runs: the trials stay undone (counted in
  /// StudyReport::trials_deferred) for a later run without it. Decides feasibility, whose long
  /// reference runs tolerate a shared machine, apart from the timed trials, which need an
  /// otherwise idle one.
  bool reference_runs_only = false;
};

/// What runStudy did.
struct StudyReport {
  std::size_t trials_total = 0;       ///< in this shard
  std::size_t trials_already_done = 0;  ///< found in trials.jsonl and skipped
  std::size_t trials_run = 0;         ///< finished by this call (infeasible scenarios included)
  std::size_t filters_run = 0;        ///< feasibility filter runs made by this call
  std::size_t infeasible_scenarios = 0;  ///< of this shard
  std::size_t failed_units = 0;      ///< units whose process failed (trials: recorded with `error`)
  /// Trials left undone because their scenario's reference run failed (not recorded: a resumed
  /// run retries it).
  std::size_t trials_left = 0;
  /// Trials not run because of StudyOptions::reference_runs_only (their scenarios decided or not).
  std::size_t trials_deferred = 0;
  double wall_s = 0.0;                ///< s of wall-clock time of the call
};

/// Prepares DIR for `protocol` and `shard` (creating protocol.json, or checking it matches).
/// Throws InputError(DIR/protocol.json, field, reason) on a mismatch or a corrupt file. With
/// other processes about, call it holding DirectoryLock(DIR) (trials_file.h) (runStudy does).
void prepareStudyDirectory(const std::string& dir, const MonteCarloProtocol& protocol, const Shard& shard);
/// What prepareStudyDirectory would refuse, checked without writing anything (`ezlift montecarlo
/// --dry-run`): nothing when DIR does not exist or holds no protocol.json and no results (a new
/// study); otherwise the same InputError for a mismatch, a corrupt file or results without a
/// protocol.json.
void checkStudyDirectory(const std::string& dir, const MonteCarloProtocol& protocol, const Shard& shard);
/// Reads DIR/protocol.json. Throws InputError when it is missing or corrupt.
std::pair<MonteCarloProtocol, Shard> readStudyDirectory(const std::string& dir);
/// Parses the text of a protocol.json (`path` names it in errors). Pure.
std::pair<MonteCarloProtocol, Shard> parseStudyDirectoryJson(const std::string& text, const std::string& path);

/// Runs (or resumes) the study's shard into options.dir. Throws InputError for a bad directory
/// or jobs value; an error while recording (e.g. a full disk) stops the run and is rethrown after
/// the units in flight end.
StudyReport runStudy(const MonteCarloProtocol& protocol, const StudyOptions& options);

/// What mergeStudies wrote.
struct MergeReport {
  std::size_t trials = 0;           ///< trial lines in the merged directory
  std::size_t expected_trials = 0;  ///< trials of the whole protocol
  std::size_t filters = 0;          ///< filter lines in the merged directory
  std::vector<std::string> missing_shards;  ///< "i/n" not among the inputs
};

/// Merges shard directories of one protocol into `out` (which must not exist or be empty) as a
/// complete directory (shard 0/1; resuming it runs whatever the shards left undone). Throws
/// InputError for mixed protocols, shards given twice or of different counts, a trial present
/// in two inputs, or any record its directory's protocol and shard refuse (parseStudyRecords).
/// A merge into `out` holds its DirectoryLock while writing.
MergeReport mergeStudies(const std::string& out, const std::vector<std::string>& dirs);

/// Reads DIR/protocol.json, DIR/filter.jsonl and DIR/trials.jsonl and checks every record
/// against the protocol and shard (parseStudyRecords; the partial last line of a killed run
/// ignored). Throws InputError("DIR/trials.jsonl: line K", field, reason) for a bad record.
StudyRecords readStudyRecords(const std::string& dir);
/// readStudyRecords(dir).trials.
std::vector<TrialRecord> readTrialRecords(const std::string& dir);
/// readStudyRecords(dir).filters.
std::vector<FilterRecord> readFilterRecords(const std::string& dir);

}  // namespace ezlift::study
