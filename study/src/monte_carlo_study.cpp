// runStudy: a Monte Carlo study's shard, run or resumed in its directory (monte_carlo_study.h).
// The directory's files are study_directory.*, the progress line study_progress.h, the thread
// pool study_scheduler.*, work units work_unit.cpp and merging study_merge.cpp.
#include "ezlift/study/monte_carlo_study.h"

#include <chrono>
#include <exception>
#include <set>
#include <string>
#include <vector>

#include "ezlift/io/input_error.h"
#include "ezlift/study/monte_carlo_records.h"
#include "ezlift/study/trials_file.h"
#include "study_directory.h"
#include "study_progress.h"
#include "study_scheduler.h"

namespace ezlift::study {

using namespace detail;

StudyReport runStudy(const MonteCarloProtocol& protocol, const StudyOptions& options) {
  validateProtocol(protocol);
  if (options.jobs < 1 || options.jobs > 256) throw InputError("<argument>", "--jobs", "must be in [1, 256]");
  if (!options.executor) throw std::invalid_argument("runStudy: no executor");
  const auto t0 = std::chrono::steady_clock::now();
  // The lock before anything is written: a second run (another protocol or the same one) is
  // refused before it can touch protocol.json, which this run's workers read.
  makeDirectory(options.dir);
  const DirectoryLock lock(options.dir);
  prepareStudyDirectory(options.dir, protocol, options.shard);
  TrialsFileAppender filter_file(filterPath(options.dir));
  TrialsFileAppender trials_file(trialsPath(options.dir));
  // Resume only from records this protocol's runs could have written (monte_carlo_records.h).
  const StudyRecords existing = parseStudyRecords(protocol, options.shard, filter_file.existing().lines, filterPath(options.dir),
                                                  trials_file.existing().lines, trialsPath(options.dir));

  const std::vector<ScenarioRef> scenarios = studyScenarios(protocol, options.shard);
  std::set<std::string> done;
  for (const auto& t : existing.trials) done.insert(trialKeyString(t.key));
  const std::vector<TrialKey> trials = studyTrials(protocol, scenarios);
  StudyReport report;
  report.trials_total = trials.size();
  for (const auto& t : trials) {
    if (done.count(trialKeyString(t))) ++report.trials_already_done;
  }

  std::string max_key;
  double max_value = -1.0;
  for (const auto& b : protocol.budgets) {
    if (b.value > max_value) max_value = b.value, max_key = b.key;
  }
  Progress progress(options, report.trials_total, report.trials_already_done, max_key);

  StudyScheduler scheduler(protocol, options, filter_file, trials_file, progress);
  for (const auto& f : existing.filters) scheduler.addKnownFilter(f);
  for (const auto& t : trials) {
    if (!done.count(trialKeyString(t))) scheduler.addPendingTrial(t);
  }
  std::exception_ptr error;
  try {
    scheduler.schedule(scenarios);
    scheduler.run(options.jobs);
  } catch (...) {
    error = std::current_exception();
  }
  progress.finish();
  if (error) std::rethrow_exception(error);

  for (const auto& s : scenarios) {
    const FilterRecord* f = scheduler.filter(s.zones, s.index);
    if (f && !f->feasible) ++report.infeasible_scenarios;
  }
  report.trials_run = scheduler.trialsRun();
  report.filters_run = scheduler.filtersRun();
  report.failed_units = scheduler.failedUnits();
  report.trials_left = scheduler.trialsLeft();
  report.trials_deferred = scheduler.trialsDeferred();
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace ezlift::study
