#include "study_scheduler.h"

#include <stdexcept>
#include <thread>

#include "ezlift/io/input_error.h"
#include "ezlift/study/monte_carlo_records.h"

namespace ezlift::study::detail {

StudyScheduler::StudyScheduler(const MonteCarloProtocol& protocol, const StudyOptions& options,
                               TrialsFileAppender& filter_file, TrialsFileAppender& trials_file, Progress& progress)
    : protocol_(protocol), options_(options), filter_file_(filter_file), trials_file_(trials_file), progress_(progress) {}

void StudyScheduler::addKnownFilter(const FilterRecord& filter) {
  filters_.emplace(filterKeyString(filter.zones, filter.scenario), filter);
}

void StudyScheduler::addPendingTrial(const TrialKey& trial) {
  waiting_[filterKeyString(trial.zones, trial.scenario)].push_back(trial);
}

const FilterRecord* StudyScheduler::filter(int zones, int scenario) const {
  std::lock_guard<std::mutex> lk(mutex_);
  const auto f = filters_.find(filterKeyString(zones, scenario));
  return f == filters_.end() ? nullptr : &f->second;
}

void StudyScheduler::schedule(const std::vector<ScenarioRef>& scenarios) {
  std::vector<TrialRecord> infeasible;
  for (const auto& s : scenarios) {
    const std::string k = filterKeyString(s.zones, s.index);
    const auto f = filters_.find(k);
    if (f != filters_.end()) {
      releaseLocked(f->second, infeasible);  // no other thread yet
    } else if (waiting_.count(k)) {
      filter_queue_.push_back(s);
    }
  }
  for (const auto& r : infeasible) recordTrial(r);
}

void StudyScheduler::recordTrial(const TrialRecord& record) {
  try {
    checkTrialRecord(protocol_, options_.shard, record, "trial record of " + trialKeyString(record.key));
  } catch (const InputError& e) {
    // Never write a line that summary and resume would refuse; a bug, not bad input.
    throw std::logic_error(std::string("ezlift montecarlo: refusing to record an invalid trial: ") + e.what());
  }
  trials_file_.append(trialToJsonLine(record));
  ++trials_run_;
  progress_.trialDone(record);
}

void StudyScheduler::releaseLocked(const FilterRecord& filter, std::vector<TrialRecord>& infeasible) {
  auto it = waiting_.find(filterKeyString(filter.zones, filter.scenario));
  if (it == waiting_.end()) return;
  for (const auto& t : it->second) {
    if (filter.feasible || protocol_.feasibility == Feasibility::kAnySolved) {
      ready_.push_back(t);
    } else {
      infeasible.push_back(infeasibleTrial(protocol_, t));
    }
  }
  waiting_.erase(it);
}

void StudyScheduler::runTrialUnits(const TrialKey& t, const FilterRecord& reference) {
  const PlannerVariant variant = parsePlannerVariant(t.planner);
  std::vector<std::vector<std::size_t>> runs;
  if (budgetsFromOneRun(variant.name)) {
    runs.push_back({});
  } else {
    for (std::size_t i = 0; i < protocol_.budgets.size(); ++i) runs.push_back({i});
  }
  std::vector<TrialRecord> results;
  std::string error;
  for (const auto& indices : runs) {
    WorkUnit u{WorkUnit::Kind::kTrial, t.zones, t.scenario, t.planner, t.checker, indices, t.threads};
    try {
      const std::string source = "trial output of '" + workUnitToString(u) + "'";
      results.push_back(trialFromJsonLine(options_.executor(u), source));
      if (!(results.back().key == t)) throw std::runtime_error("the trial process answered for another trial");
      checkTrialRecord(protocol_, options_.shard, results.back(), source, indices);
    } catch (const std::exception& e) {
      error = e.what();
      break;
    }
  }
  TrialRecord r = !error.empty()        ? failedTrial(protocol_, t, error)
                  : results.size() == 1 ? results.front()
                                        : combineRuns(protocol_, results);
  if (!error.empty()) ++failed_;
  r.feasible = reference.feasible;  // the reference run's verdict (monte_carlo_trial.h)
  r.reference_length = reference.length;
  recordTrial(r);
}

void StudyScheduler::runFilterUnit(const ScenarioRef& s) {
  FilterRecord f;
  WorkUnit u{WorkUnit::Kind::kFilter, s.zones, s.index, "", "", {}};
  try {
    const std::string source = "filter output of '" + workUnitToString(u) + "'";
    f = filterFromJsonLine(options_.executor(u), source);
    if (f.zones != s.zones || f.scenario != s.index) throw std::runtime_error("the filter process answered for another scenario");
    checkFilterRecord(protocol_, options_.shard, f, source);
  } catch (const std::exception& e) {
    // Not recorded: deciding feasibility from a crash would bias the study. The scenario's
    // trials stay undone and a resumed run retries its reference run.
    ++failed_;
    if (options_.progress) *options_.progress << "\nezlift montecarlo: " << e.what() << "\n" << std::flush;
    {
      std::lock_guard<std::mutex> lk(mutex_);
      const auto it = waiting_.find(filterKeyString(s.zones, s.index));
      if (it != waiting_.end()) {
        trials_left_ += it->second.size();
        waiting_.erase(it);
      }
      --filters_in_flight_;
    }
    changed_.notify_all();
    return;
  }
  filter_file_.append(filterToJsonLine(f));
  ++filters_run_;
  std::vector<TrialRecord> infeasible;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    filters_[filterKeyString(f.zones, f.scenario)] = f;
    releaseLocked(f, infeasible);
    --filters_in_flight_;
  }
  for (const auto& r : infeasible) recordTrial(r);
  changed_.notify_all();
}

void StudyScheduler::work() {
  for (;;) {
    std::unique_lock<std::mutex> lk(mutex_);
    // A unit starts when its cores are free (a trial with K threads takes min(K, jobs)); with
    // nothing left to start and no filter in flight (which could release trials) this worker ends.
    const bool trials = !options_.reference_runs_only;
    const auto trial_fits = [&] { return trials && !ready_.empty() && cores_used_ + cores(ready_.front()) <= jobs_; };
    const auto filter_fits = [&] { return !filter_queue_.empty() && cores_used_ + 1 <= jobs_; };
    const auto all_started = [&] {
      return (!trials || ready_.empty()) && filter_queue_.empty() && filters_in_flight_ == 0;
    };
    changed_.wait(lk, [&] { return stop_ || trial_fits() || filter_fits() || all_started(); });
    if (stop_) return;
    if (trial_fits()) {
      const TrialKey t = ready_.front();
      ready_.pop_front();
      const FilterRecord reference = filters_.at(filterKeyString(t.zones, t.scenario));  // ready: decided
      cores_used_ += cores(t);
      lk.unlock();
      runTrialUnits(t, reference);
      lk.lock();
      cores_used_ -= cores(t);
      lk.unlock();
      changed_.notify_all();
      continue;
    }
    if (filter_fits()) {
      const ScenarioRef s = filter_queue_.front();
      filter_queue_.pop_front();
      ++filters_in_flight_;
      ++cores_used_;
      lk.unlock();
      runFilterUnit(s);
      lk.lock();
      --cores_used_;
      lk.unlock();
      changed_.notify_all();
      continue;
    }
    if (all_started()) return;  // nothing ready, no filter pending or in flight
  }
}

void StudyScheduler::run(int jobs) {
  const auto worker = [this]() {
    try {
      work();
    } catch (...) {
      std::lock_guard<std::mutex> lk(mutex_);
      if (!first_error_) first_error_ = std::current_exception();
      stop_ = true;
      changed_.notify_all();
    }
  };
  jobs_ = static_cast<unsigned int>(std::max(jobs, 1));
  std::vector<std::thread> pool;
  for (int i = 0; i < jobs; ++i) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  if (first_error_) std::rethrow_exception(first_error_);
}

}  // namespace ezlift::study::detail
