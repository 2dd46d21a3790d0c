#include "ezlift/study/monte_carlo_study.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <dirent.h>
#include <iomanip>
#include <map>
#include <mutex>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "ezlift/geometry/input_error.h"
#include "ezlift/geometry/text_file.h"
#include "ezlift/study/child_process.h"
#include "ezlift/study/monte_carlo_records.h"
#include "ezlift/study/trials_file.h"

namespace ezlift::study {


using Json = nlohmann::json;

namespace {

constexpr const char* kFormat = "ezlift-montecarlo/1";

std::string protocolPath(const std::string& dir) { return dir + "/protocol.json"; }
std::string filterPath(const std::string& dir) { return dir + "/filter.jsonl"; }
std::string trialsPath(const std::string& dir) { return dir + "/trials.jsonl"; }

bool isDirectory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

// True when the directory holds nothing but (optionally) `ignored`.
bool isEmptyDirectory(const std::string& path, const std::string& ignored = "") {
  DIR* d = ::opendir(path.c_str());
  if (!d) return false;
  bool empty = true;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name != "." && name != ".." && name != ignored) {
      empty = false;
      break;
    }
  }
  ::closedir(d);
  return empty;
}

void makeDirectory(const std::string& dir) {
  if (isDirectory(dir)) return;
  if (::mkdir(dir.c_str(), 0755) != 0) {
    const int e = errno;  // before isDirectory's stat (ENOENT) overwrites it
    if (e == EEXIST && isDirectory(dir)) return;  // another process made it meanwhile
    if (e == EEXIST) throw InputError(dir, "(directory)", "exists and is not a directory");
    throw InputError(dir, "(directory)", std::string("cannot create: ") + std::strerror(e));
  }
  syncDirectoryOf(dir);  // the new directory's entry in its parent
}

std::string directoryJson(const MonteCarloProtocol& p, const Shard& s) {
  Json j;
  j["format"] = kFormat;
  j["protocol"] = Json::parse(protocolToJson(p));
  j["shard"] = shardToString(s);
  return j.dump(1) + "\n";
}

std::string sequence(const std::vector<std::size_t>& v) {
  if (v.empty()) return "all";
  std::string s;
  for (std::size_t i : v) s += (s.empty() ? "" : ",") + std::to_string(i);
  return s;
}

// Progress on stderr: done/total, ETA, success rate at the largest budget.
class Progress {
 public:
  Progress(const StudyOptions& o, std::size_t total, std::size_t done, std::string max_key)
      : out_(o.progress), terminal_(o.progress_is_terminal), interval_(o.progress_interval_s), total_(total),
        done_at_start_(done), done_(done), max_key_(std::move(max_key)), start_(Clock::now()), last_(start_) {}

  void trialDone(const TrialRecord& r) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    if (r.feasible) {
      ++feasible_;
      for (const auto& [key, o] : r.budgets) {
        if (key == max_key_ && o.solved) ++solved_;
      }
    }
    print(false);
  }
  void finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    print(true);
    if (out_ && terminal_) *out_ << "\n" << std::flush;
  }

 private:
  using Clock = std::chrono::steady_clock;
  void print(bool final_line) {
    if (!out_) return;
    const auto now = Clock::now();
    if (!terminal_ && !final_line && std::chrono::duration<double>(now - last_).count() < interval_) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const std::size_t ran = done_ - done_at_start_;
    std::ostringstream line;
    line << "ezlift montecarlo: " << done_ << "/" << total_ << " trials";
    if (ran > 0 && done_ < total_) {
      const double eta = elapsed / static_cast<double>(ran) * static_cast<double>(total_ - done_);
      line << ", ETA " << formatDuration(eta);
    }
    line << ", elapsed " << formatDuration(elapsed);
    if (feasible_ > 0) {
      line << ", success@" << max_key_ << " " << std::fixed << std::setprecision(1)
           << 100.0 * static_cast<double>(solved_) / static_cast<double>(feasible_) << "% of " << feasible_ << " feasible";
    }
    if (terminal_) {
      *out_ << "\r" << line.str() << "\033[K" << std::flush;
    } else {
      *out_ << line.str() << "\n" << std::flush;
    }
  }
  static std::string formatDuration(double s) {
    std::ostringstream o;
    const long t = std::lround(s);
    if (t >= 3600) o << t / 3600 << "h" << std::setw(2) << std::setfill('0') << (t % 3600) / 60 << "m";
    else if (t >= 60) o << t / 60 << "m" << std::setw(2) << std::setfill('0') << t % 60 << "s";
    else o << std::fixed << std::setprecision(1) << s << "s";
    return o.str();
  }

  std::ostream* out_;
  bool terminal_;
  double interval_;
  std::size_t total_, done_at_start_, done_;
  std::size_t feasible_ = 0, solved_ = 0;
  std::string max_key_;
  Clock::time_point start_, last_;
  std::mutex mutex_;
};

std::string lastLine(const std::string& text) {
  std::string t = text;
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r')) t.pop_back();
  const auto nl = t.rfind('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

}  // namespace

std::string workUnitToString(const WorkUnit& u) {
  if (u.kind == WorkUnit::Kind::kFilter) return "filter " + std::to_string(u.zones) + " " + std::to_string(u.scenario);
  return "trial " + std::to_string(u.zones) + " " + std::to_string(u.scenario) + " " + u.planner + " " + u.checker + " " +
         sequence(u.budget_indices);
}

WorkUnit workUnitFromString(const std::string& text) {
  std::istringstream in(text);
  std::string kind;
  WorkUnit u;
  const auto bad = [&]() { return InputError("<argument>", "work unit", "malformed: '" + text + "'"); };
  if (!(in >> kind)) throw bad();
  if (kind == "filter") {
    u.kind = WorkUnit::Kind::kFilter;
    if (!(in >> u.zones >> u.scenario)) throw bad();
  } else if (kind == "trial") {
    u.kind = WorkUnit::Kind::kTrial;
    std::string budgets;
    if (!(in >> u.zones >> u.scenario >> u.planner >> u.checker >> budgets)) throw bad();
    if (budgets != "all") {
      std::stringstream b(budgets);
      for (std::string item; std::getline(b, item, ',');) {
        if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos || item.size() > 6) throw bad();
        u.budget_indices.push_back(static_cast<std::size_t>(std::stoul(item)));
      }
    }
  } else {
    throw bad();
  }
  std::string rest;
  if (in >> rest) throw bad();
  return u;
}

std::string runWorkUnit(const MonteCarloProtocol& protocol, const WorkUnit& u) {
  if (u.zones < 0 || u.scenario < 0 || u.scenario >= protocol.scenarios ||
      std::find(protocol.zones.begin(), protocol.zones.end(), u.zones) == protocol.zones.end()) {
    throw InputError("<argument>", "work unit", "scenario " + filterKeyString(u.zones, u.scenario) + " is not in the protocol");
  }
  if (u.kind == WorkUnit::Kind::kFilter) return filterToJsonLine(runFilter(protocol, scenarioRef(protocol, u.zones, u.scenario)));
  for (std::size_t i : u.budget_indices) {
    if (i >= protocol.budgets.size()) throw InputError("<argument>", "work unit", "budget index out of range");
  }
  if (std::find(protocol.planners.begin(), protocol.planners.end(), u.planner) == protocol.planners.end() ||
      std::find(protocol.checkers.begin(), protocol.checkers.end(), u.checker) == protocol.checkers.end()) {
    throw InputError("<argument>", "work unit", "planner or checker not in the protocol");
  }
  return trialToJsonLine(runTrial(protocol, {u.zones, u.scenario, u.planner, u.checker}, u.budget_indices));
}

WorkExecutor childProcessExecutor(const std::string& program, const std::vector<std::string>& prefix_args) {
  return [program, prefix_args](const WorkUnit& unit) {
    std::vector<std::string> argv = {program};
    argv.insert(argv.end(), prefix_args.begin(), prefix_args.end());
    argv.push_back(workUnitToString(unit));
    const ChildResult r = runChildProcess(argv);
    if (!r.ok()) {
      const std::string why = lastLine(r.err);
      throw std::runtime_error("the process of '" + workUnitToString(unit) + "' failed: " + r.describe() +
                               (why.empty() ? "" : ": " + why));
    }
    return lastLine(r.out);
  };
}

WorkExecutor inProcessExecutor(const MonteCarloProtocol& protocol) {
  return [protocol](const WorkUnit& unit) { return runWorkUnit(protocol, unit); };
}

void prepareStudyDirectory(const std::string& dir, const MonteCarloProtocol& protocol, const Shard& shard) {
  makeDirectory(dir);
  if (!exists(protocolPath(dir))) {
    if (exists(trialsPath(dir)) || exists(filterPath(dir))) {
      throw InputError(protocolPath(dir), "(file)", "missing, but the directory holds results: refusing to guess their protocol");
    }
    geometry::writeTextFileAtomically(protocolPath(dir), directoryJson(protocol, shard));
    return;
  }
  const auto [stored, stored_shard] = readStudyDirectory(dir);
  const std::string diff = protocolDifference(stored, protocol);
  if (!diff.empty()) {
    throw InputError(protocolPath(dir), "protocol." + diff,
                     "differs from this command's (mixed protocols): rerun with the stored parameters or use another --out");
  }
  if (stored_shard.index != shard.index || stored_shard.count != shard.count) {
    throw InputError(protocolPath(dir), "shard",
                     "the directory holds shard " + shardToString(stored_shard) + ", not " + shardToString(shard));
  }
}

std::pair<MonteCarloProtocol, Shard> readStudyDirectory(const std::string& dir) {
  const std::string path = protocolPath(dir);
  if (!isDirectory(dir)) throw InputError(dir, "(directory)", "not a directory");
  return parseStudyDirectoryJson(geometry::readTextFile(path, 1 << 20), path);
}

std::pair<MonteCarloProtocol, Shard> parseStudyDirectoryJson(const std::string& text, const std::string& path) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw InputError(path, "(json)", "invalid JSON at byte " + std::to_string(e.byte));
  } catch (const Json::exception&) {  // out_of_range: a number beyond a double (found by fuzzing)
    throw InputError(path, "(json)", "a number is out of range of a double");
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat) {
    throw InputError(path, "format", std::string("expected \"") + kFormat + "\"");
  }
  for (const auto& [k, v] : j.items()) {
    (void)v;
    if (k != "format" && k != "protocol" && k != "shard") throw InputError(path, k, "unknown key");
  }
  if (!j.contains("protocol") || !j["protocol"].is_object()) throw InputError(path, "protocol", "missing");
  if (!j.contains("shard") || !j["shard"].is_string()) throw InputError(path, "shard", "missing");
  MonteCarloProtocol p;
  try {
    p = protocolFromJson(j["protocol"].dump(), path);
  } catch (const InputError& e) {
    throw InputError(path, "protocol." + e.field(), e.reason());
  }
  Shard s;
  try {
    s = parseShard(j["shard"].get<std::string>());
  } catch (const InputError& e) {
    throw InputError(path, "shard", e.reason());
  }
  return {p, s};
}

StudyRecords readStudyRecords(const std::string& dir) {
  const auto [protocol, shard] = readStudyDirectory(dir);
  return parseStudyRecords(protocol, shard, readTrialsFile(filterPath(dir)).lines, filterPath(dir),
                           readTrialsFile(trialsPath(dir)).lines, trialsPath(dir));
}

std::vector<TrialRecord> readTrialRecords(const std::string& dir) { return readStudyRecords(dir).trials; }

std::vector<FilterRecord> readFilterRecords(const std::string& dir) { return readStudyRecords(dir).filters; }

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
  std::set<std::string> in_shard;
  for (const auto& s : scenarios) in_shard.insert(filterKeyString(s.zones, s.index));

  std::map<std::string, FilterRecord> filters;
  for (const auto& f : existing.filters) filters.emplace(filterKeyString(f.zones, f.scenario), f);
  std::set<std::string> done;
  for (const auto& t : existing.trials) done.insert(trialKeyString(t.key));

  const std::vector<TrialKey> trials = studyTrials(protocol, scenarios);
  StudyReport report;
  report.trials_total = trials.size();
  std::map<std::string, std::vector<TrialKey>> waiting;  // per scenario: trials not done yet
  for (const auto& t : trials) {
    if (done.count(trialKeyString(t))) {
      ++report.trials_already_done;
    } else {
      waiting[filterKeyString(t.zones, t.scenario)].push_back(t);
    }
  }

  std::string max_key;
  double max_value = -1.0;
  for (const auto& b : protocol.budgets) {
    if (b.value > max_value) max_value = b.value, max_key = b.key;
  }
  Progress progress(options, report.trials_total, report.trials_already_done, max_key);

  std::mutex mutex;
  std::condition_variable changed;
  std::deque<TrialKey> ready;
  std::deque<ScenarioRef> filter_queue;
  int filters_in_flight = 0;
  std::atomic<std::size_t> failed{0}, trials_run{0}, filters_run{0}, trials_left{0};

  const auto recordTrial = [&](const TrialRecord& r) {
    try {
      checkTrialRecord(protocol, options.shard, r, "trial record of " + trialKeyString(r.key));
    } catch (const InputError& e) {
      // Never write a line that summary and resume would refuse; a bug, not bad input.
      throw std::logic_error(std::string("ezlift montecarlo: refusing to record an invalid trial: ") + e.what());
    }
    trials_file.append(trialToJsonLine(r));
    ++trials_run;
    progress.trialDone(r);
  };
  std::vector<TrialRecord> infeasible_now;
  // Called with the lock held once a scenario's filter is known.
  const auto release = [&](const FilterRecord& f, std::vector<TrialRecord>& infeasible) {
    auto it = waiting.find(filterKeyString(f.zones, f.scenario));
    if (it == waiting.end()) return;
    for (const auto& t : it->second) {
      if (f.feasible) {
        ready.push_back(t);
      } else {
        TrialRecord r = infeasibleTrial(protocol, t);
        infeasible.push_back(r);
      }
    }
    waiting.erase(it);
  };

  for (const auto& s : scenarios) {
    const std::string k = filterKeyString(s.zones, s.index);
    const auto f = filters.find(k);
    if (f != filters.end()) {
      if (!f->second.feasible) ++report.infeasible_scenarios;
      release(f->second, infeasible_now);
    } else if (waiting.count(k)) {
      filter_queue.push_back(s);
    }
  }
  for (const auto& r : infeasible_now) recordTrial(r);

  const auto referenceLength = [&](const TrialKey& t) -> std::optional<double> {
    const auto f = filters.find(filterKeyString(t.zones, t.scenario));
    return f == filters.end() ? std::nullopt : f->second.length;
  };

  std::exception_ptr first_error;
  bool stop = false;
  const auto work = [&]() {
    for (;;) {
      std::unique_lock<std::mutex> lk(mutex);
      changed.wait(lk, [&] { return stop || !ready.empty() || !filter_queue.empty() || filters_in_flight == 0; });
      if (stop) return;
      if (!ready.empty()) {
        const TrialKey t = ready.front();
        ready.pop_front();
        const std::optional<double> reference = referenceLength(t);
        lk.unlock();
        const PlannerVariant variant = parsePlannerVariant(t.planner);
        std::vector<std::vector<std::size_t>> runs;
        if (budgetsFromOneRun(variant.name)) {
          runs.push_back({});
        } else {
          for (std::size_t i = 0; i < protocol.budgets.size(); ++i) runs.push_back({i});
        }
        std::vector<TrialRecord> results;
        std::string error;
        for (const auto& indices : runs) {
          WorkUnit u{WorkUnit::Kind::kTrial, t.zones, t.scenario, t.planner, t.checker, indices};
          try {
            const std::string source = "trial output of '" + workUnitToString(u) + "'";
            results.push_back(trialFromJsonLine(options.executor(u), source));
            if (!(results.back().key == t)) throw std::runtime_error("the trial process answered for another trial");
            checkTrialRecord(protocol, options.shard, results.back(), source, indices);
          } catch (const std::exception& e) {
            error = e.what();
            break;
          }
        }
        TrialRecord r = !error.empty() ? failedTrial(protocol, t, error)
                        : results.size() == 1 ? results.front()
                                              : combineRuns(protocol, results);
        if (!error.empty()) ++failed;
        r.reference_length = reference;
        recordTrial(r);
        continue;
      }
      if (!filter_queue.empty()) {
        const ScenarioRef s = filter_queue.front();
        filter_queue.pop_front();
        ++filters_in_flight;
        lk.unlock();
        FilterRecord f;
        WorkUnit u{WorkUnit::Kind::kFilter, s.zones, s.index, "", "", {}};
        bool filtered = true;
        try {
          const std::string source = "filter output of '" + workUnitToString(u) + "'";
          f = filterFromJsonLine(options.executor(u), source);
          if (f.zones != s.zones || f.scenario != s.index) throw std::runtime_error("the filter process answered for another scenario");
          checkFilterRecord(protocol, options.shard, f, source);
        } catch (const std::exception& e) {
          // Not recorded: deciding feasibility from a crash would bias the study. The scenario's
          // trials stay undone and a resumed run retries its reference run.
          filtered = false;
          ++failed;
          if (options.progress) *options.progress << "\nezlift montecarlo: " << e.what() << "\n" << std::flush;
        }
        if (!filtered) {
          lk.lock();
          const auto it = waiting.find(filterKeyString(s.zones, s.index));
          if (it != waiting.end()) {
            trials_left += it->second.size();
            waiting.erase(it);
          }
          --filters_in_flight;
          lk.unlock();
          changed.notify_all();
          continue;
        }
        filter_file.append(filterToJsonLine(f));
        ++filters_run;
        std::vector<TrialRecord> infeasible;
        lk.lock();
        filters[filterKeyString(f.zones, f.scenario)] = f;
        release(f, infeasible);
        --filters_in_flight;
        lk.unlock();
        for (const auto& r : infeasible) recordTrial(r);
        changed.notify_all();
        continue;
      }
      return;  // nothing ready, no filter pending or in flight
    }
  };
  // A failure to record (e.g. a full disk) stops every worker and is rethrown: never lost silently.
  const auto worker = [&]() {
    try {
      work();
    } catch (...) {
      std::lock_guard<std::mutex> lk(mutex);
      if (!first_error) first_error = std::current_exception();
      stop = true;
      changed.notify_all();
    }
  };

  std::vector<std::thread> pool;
  for (int i = 0; i < options.jobs; ++i) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  progress.finish();
  if (first_error) std::rethrow_exception(first_error);

  report.infeasible_scenarios = 0;
  for (const auto& s : scenarios) {
    const auto f = filters.find(filterKeyString(s.zones, s.index));
    if (f != filters.end() && !f->second.feasible) ++report.infeasible_scenarios;
  }
  report.trials_run = trials_run.load();
  report.filters_run = filters_run.load();
  report.failed_units = failed.load();
  report.trials_left = trials_left.load();
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

MergeReport mergeStudies(const std::string& out, const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw InputError("<argument>", "DIR", "expected at least one study directory to merge");
  if (exists(out) && !(isDirectory(out) && isEmptyDirectory(out, "lock"))) {
    throw InputError(out, "(directory)", "exists and is not empty: merge into a new directory");
  }
  const auto [protocol, first_shard] = readStudyDirectory(dirs.front());
  std::map<int, std::string> shard_dirs;
  std::map<std::string, std::string> trial_source, filter_source;
  std::map<std::string, std::string> trial_lines, filter_lines;
  for (const auto& dir : dirs) {
    const auto [p, shard] = readStudyDirectory(dir);
    const std::string diff = protocolDifference(protocol, p);
    if (!diff.empty()) {
      throw InputError(protocolPath(dir), "protocol." + diff, "differs from " + protocolPath(dirs.front()) + " (mixed protocols)");
    }
    if (shard.count != first_shard.count) {
      throw InputError(protocolPath(dir), "shard", "shard " + shardToString(shard) + " does not match " + shardToString(first_shard) +
                                                       " of " + dirs.front());
    }
    if (!shard_dirs.emplace(shard.index, dir).second) {
      throw InputError(protocolPath(dir), "shard", "shard " + shardToString(shard) + " is also in " + shard_dirs[shard.index]);
    }
    // Every record checked against its directory's protocol and shard (monte_carlo_records.h).
    const StudyRecords records = parseStudyRecords(p, shard, readTrialsFile(filterPath(dir)).lines, filterPath(dir),
                                                   readTrialsFile(trialsPath(dir)).lines, trialsPath(dir));
    for (const auto& f : records.filters) filter_lines[filterKeyString(f.zones, f.scenario)] = filterToJsonLine(f);
    for (const auto& t : records.trials) {
      const std::string k = trialKeyString(t.key);
      if (trial_source.count(k)) throw InputError(trialsPath(dir), k, "trial also in " + trial_source[k]);
      trial_source[k] = dir;
      trial_lines[k] = trialToJsonLine(t);
    }
  }
  MergeReport report;
  for (int i = 0; i < first_shard.count; ++i) {
    if (!shard_dirs.count(i)) report.missing_shards.push_back(shardToString({i, first_shard.count}));
  }
  const std::vector<ScenarioRef> all = studyScenarios(protocol);
  std::string filters_text, trials_text;
  for (const auto& s : all) {
    const auto f = filter_lines.find(filterKeyString(s.zones, s.index));
    if (f != filter_lines.end()) {
      filters_text += f->second + "\n";
      ++report.filters;
    }
  }
  const std::vector<TrialKey> keys = studyTrials(protocol, all);
  report.expected_trials = keys.size();
  for (const auto& k : keys) {
    const auto t = trial_lines.find(trialKeyString(k));
    if (t != trial_lines.end()) {
      trials_text += t->second + "\n";
      ++report.trials;
    }
  }
  makeDirectory(out);
  // Two merges into one new directory: the second is refused instead of mixing its files in.
  const DirectoryLock lock(out);
  if (!isEmptyDirectory(out, "lock")) throw InputError(out, "(directory)", "exists and is not empty: merge into a new directory");
  if (!filters_text.empty()) geometry::writeTextFileAtomically(filterPath(out), filters_text);
  if (!trials_text.empty()) geometry::writeTextFileAtomically(trialsPath(out), trials_text);
  geometry::writeTextFileAtomically(protocolPath(out), directoryJson(protocol, Shard{}));
  return report;
}

}  // namespace ezlift::study
