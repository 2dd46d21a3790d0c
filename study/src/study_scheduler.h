#pragma once
// Private to ezlift::study: runs a Monte Carlo study's outstanding units on a pool of threads.
//
// Each scenario's feasibility filter runs first; once its verdict is known, the scenario's trials
// become ready (feasible, or every scenario under Feasibility::kAnySolved) or are recorded as
// infeasible without running. A filter
// whose unit fails is not recorded: its scenario's trials stay undone, and a resumed run retries
// it. A failed trial is recorded with its error. A failure to record (e.g. a full disk) stops
// every worker and is rethrown by run() after the units in flight end: never lost silently.

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ezlift/study/monte_carlo_protocol.h"
#include "ezlift/study/monte_carlo_study.h"
#include "ezlift/study/monte_carlo_trial.h"
#include "ezlift/study/trials_file.h"
#include "study_progress.h"

namespace ezlift::study::detail {

class StudyScheduler {
 public:
  /// `filter_file`, `trials_file` and `progress` must outlive the scheduler.
  StudyScheduler(const MonteCarloProtocol& protocol, const StudyOptions& options, TrialsFileAppender& filter_file,
                 TrialsFileAppender& trials_file, Progress& progress);

  /// Before run(): a filter verdict already on file.
  void addKnownFilter(const FilterRecord& filter);
  /// Before run(): a trial still to be done (its scenario's verdict known or not).
  void addPendingTrial(const TrialKey& trial);
  /// Before run(), after the calls above: queues the filters of the scenarios (in this order)
  /// that have pending trials and no verdict yet, and records the trials of scenarios already
  /// known to be infeasible.
  void schedule(const std::vector<ScenarioRef>& scenarios);

  /// Runs everything on `jobs` threads; returns when all is done (or rethrows a recording error).
  /// `jobs` is also a budget of cores: a trial with K threads takes min(K, jobs) of them, a
  /// filter run 1, and a unit starts only when its cores are free (FIFO for trials).
  void run(int jobs);

  /// The verdict of a scenario, if known.
  const FilterRecord* filter(int zones, int scenario) const;
  std::size_t trialsRun() const { return trials_run_.load(); }
  std::size_t filtersRun() const { return filters_run_.load(); }
  std::size_t failedUnits() const { return failed_.load(); }
  std::size_t trialsLeft() const { return trials_left_.load(); }
  /// After run(): trials ready but not started (StudyOptions::reference_runs_only).
  std::size_t trialsDeferred() const {
    const std::lock_guard<std::mutex> lk(mutex_);
    return ready_.size();
  }

 private:
  void work();
  /// Appends a trial record (checked first: never a line summary and resume would refuse).
  void recordTrial(const TrialRecord& record);
  /// With mutex_ held: the scenario's waiting trials become ready (feasible) or go to
  /// `infeasible` as records to be written once the lock is released.
  void releaseLocked(const FilterRecord& filter, std::vector<TrialRecord>& infeasible);
  /// Runs a trial's units (one per budget unless the planner reports every budget from one run).
  void runTrialUnits(const TrialKey& trial, const FilterRecord& reference);
  void runFilterUnit(const ScenarioRef& scenario);
  /// The cores a trial takes: min(threads, jobs_).
  unsigned int cores(const TrialKey& trial) const { return std::min(trial.threads, jobs_); }

  const MonteCarloProtocol& protocol_;
  const StudyOptions& options_;
  TrialsFileAppender& filter_file_;
  TrialsFileAppender& trials_file_;
  Progress& progress_;

  mutable std::mutex mutex_;  // guards everything below up to stop_
  std::condition_variable changed_;
  std::map<std::string, FilterRecord> filters_;             // scenario key -> verdict
  std::map<std::string, std::vector<TrialKey>> waiting_;    // scenario key -> trials awaiting its verdict
  std::deque<TrialKey> ready_;
  std::deque<ScenarioRef> filter_queue_;
  int filters_in_flight_ = 0;
  unsigned int jobs_ = 1;        // run()'s jobs: the cores the units may take at once
  unsigned int cores_used_ = 0;  // by the units running now
  std::exception_ptr first_error_;
  bool stop_ = false;

  std::atomic<std::size_t> failed_{0}, trials_run_{0}, filters_run_{0}, trials_left_{0};
};

}  // namespace ezlift::study::detail
