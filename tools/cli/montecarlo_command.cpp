// `ezlift montecarlo`: run, merge and summarise Monte Carlo studies (ezlift/study/monte_carlo_*.h).
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "commands.h"
#include "zone_model_options.h"
#include "ezlift/geometry/bez_range.h"
#include "ezlift/io/atomic_file.h"
#include "ezlift/io/input_error.h"
#include "ezlift/io/text_file.h"
#include "ezlift/study/child_process.h"
#include "ezlift/study/monte_carlo_study.h"
#include "ezlift/study/monte_carlo_summary.h"

namespace ezlift::cli {

namespace {

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  if (!text.empty() && text.back() == ',') out.emplace_back();
  return out;
}

std::vector<int> parseZones(const std::string& text) {
  if (text.empty()) throw InputError("<argument>", "--zones", "expected a comma-separated list of zone counts");
  std::vector<int> out;
  for (const auto& item : splitList(text)) {
    if (item.empty() || item.size() > 9 || item.find_first_not_of("0123456789") != std::string::npos) {
      throw InputError("<argument>", "--zones", "'" + item + "' is not a zone count");
    }
    out.push_back(std::stoi(item));
  }
  return out;
}

// Finds a program on PATH ("" when absent).
std::string findOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream in(path ? path : "");
  for (std::string dir; std::getline(in, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

}  // namespace

int runMonteCarlo(const MonteCarloOptions& o) {
  study::MonteCarloProtocol p;
  p.unit = o.iterations ? study::BudgetUnit::kIterations : study::BudgetUnit::kSeconds;
  p.zones = parseZones(o.zones);
  p.scenarios = o.scenarios;
  p.budgets = study::parseBudgets(o.budgets, p.unit, "--budgets");
  p.planners = splitList(o.planners);
  p.checkers = splitList(o.checkers);
  p.seed = o.seed;
  const std::string filter = o.filter_budget.value_or(o.iterations ? "5000" : "10");
  const auto fb = study::parseBudgets(filter, p.unit, "--filter-budget");
  if (fb.size() != 1) throw InputError("<argument>", "--filter-budget", "expected one budget");
  p.filter_budget = fb.front();
  p.filter_planner = o.filter_planner;
  if (o.feasibility != "any-solved" && o.feasibility != "reference") {
    throw InputError("<argument>", "--feasibility", "must be any-solved or reference");
  }
  p.feasibility = o.feasibility == "reference" ? study::Feasibility::kReference : study::Feasibility::kAnySolved;
  p.threads = study::parseThreadCounts(o.threads, "--threads");
  p.max_error = o.max_error;
  if (const auto bez = std::dynamic_pointer_cast<const geometry::BezRange>(
          zoneRangeFromOptions(o.model, o.pursuer_range, o.speed_ratio, o.capture_radius))) {
    p.zone_model = "bez";
    p.pursuer_range = bez->pursuerRange();
    p.speed_ratio = bez->speedRatio();
    p.capture_radius = bez->captureRadius();
  }
  study::validateProtocol(p);
  if (o.out.empty()) throw InputError("<argument>", "--out", "required: the study directory");

  study::StudyOptions s;
  s.dir = o.out;
  s.jobs = o.jobs;
  s.shard = study::parseShard(o.shard);
  s.reference_runs_only = o.reference_runs_only;
  if (o.jobs < 1 || o.jobs > 256) throw InputError("<argument>", "--jobs", "must be in [1, 256]");
  if (o.dry_run) {
    study::checkStudyDirectory(o.out, p, s.shard);  // a resume the real run would refuse
    const auto scenarios = study::studyScenarios(p, s.shard);
    if (!o.quiet) {
      std::cerr << "ezlift montecarlo: shard " << o.shard << ": " << scenarios.size() << " scenarios, "
                << study::studyTrials(p, scenarios).size() << " trials (dry run: nothing run or written)\n";
    }
    return kExitOk;
  }
  s.executor = study::childProcessExecutor(study::currentExecutable(), {"montecarlo", "worker", o.out});
  if (!o.quiet) {
    s.progress = &std::cerr;
    s.progress_is_terminal = ::isatty(2) == 1;
  }
  const study::StudyReport r = study::runStudy(p, s);
  if (!o.quiet) {
    std::cerr << "ezlift montecarlo: " << r.trials_already_done + r.trials_run << "/" << r.trials_total << " trials of shard "
              << o.shard << " (" << r.trials_run << " now, " << r.trials_already_done << " from earlier runs; "
              << r.filters_run << " reference runs; " << r.infeasible_scenarios << " infeasible scenarios; "
              << r.failed_units << " failed) in " << r.wall_s << " s -> " << o.out << "/trials.jsonl\n";
  }
  if (r.trials_deferred > 0 && !o.quiet) {
    std::cerr << "ezlift montecarlo: " << r.trials_deferred
              << " trials deferred (--reference-runs-only); rerun without it to run them\n";
  }
  if (r.trials_left > 0) {
    std::cerr << "ezlift montecarlo: " << r.trials_left
              << " trials left undone because their reference run failed; rerun the same command to retry\n";
    return kExitInternal;
  }
  return kExitOk;
}

int runMonteCarloWorker(const std::string& dir, const std::string& unit) {
  const auto [protocol, shard] = study::readStudyDirectory(dir);
  (void)shard;
  const std::string line = study::runWorkUnit(protocol, study::workUnitFromString(unit));
  std::cout << line << "\n" << std::flush;
  // The parent reads the record from this pipe: a lost one must not look like success.
  if (!std::cout) throw std::runtime_error("montecarlo worker: cannot write the record to stdout");
  return kExitOk;
}

int runMonteCarloMerge(const MonteCarloMergeOptions& o) {
  const study::MergeReport r = study::mergeStudies(o.out, o.dirs);
  if (!o.quiet) {
    std::cerr << "ezlift montecarlo merge: " << r.trials << " of " << r.expected_trials << " trials, " << r.filters
              << " reference runs from " << o.dirs.size() << " directories -> " << o.out;
    if (!r.missing_shards.empty()) {
      std::cerr << " (incomplete: shards";
      for (const auto& m : r.missing_shards) std::cerr << " " << m;
      std::cerr << " missing)";
    } else if (r.trials < r.expected_trials) {
      std::cerr << " (incomplete: resume " << o.out << " with the study's command to finish it)";
    }
    std::cerr << "\n";
  }
  return kExitOk;
}

int runMonteCarloSummary(const MonteCarloSummaryOptions& o) {
  const auto [protocol, shard] = study::readStudyDirectory(o.dir);
  // Every record checked against the protocol and shard before anything is counted.
  const study::StudyRecords records = study::readStudyRecords(o.dir);
  const std::vector<study::TrialRecord>& trials = records.trials;
  const study::StudySummary summary = study::summarizeStudy(protocol, trials, records.filters, shard);
  std::cout << study::summaryTable(summary);
  io::writeFileAtomically(o.dir + "/summary.csv", study::summaryCsv(summary));
  char host[256] = {0};
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  const std::string log_dir = o.dir + "/ompl";
  if (::mkdir(log_dir.c_str(), 0755) != 0) {
    const int e = errno;
    struct stat st {};
    if (e != EEXIST) throw InputError(log_dir, "(directory)", std::string("cannot create: ") + std::strerror(e));
    if (::stat(log_dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) throw InputError(log_dir, "(directory)", "exists and is not a directory");
  }
  std::vector<std::string> logs;
  for (const auto& [name, text] : study::omplBenchmarkLogs(summary, trials, host)) {
    io::writeFileAtomically(log_dir + "/" + name, text);
    logs.push_back(log_dir + "/" + name);
  }
  std::string outputs = o.dir + "/summary.csv, " + log_dir + "/*.log";
  const std::string stats = findOnPath("ompl_benchmark_statistics");
  if (!stats.empty()) {
    // The tool writes the database into a staging directory of this process's own (io::AtomicFileSet):
    // two summaries of one directory at once (summary takes no lock, so that a running study can
    // be summarised) never share a temporary file, and a failed run leaves nothing behind.
    const std::string db = o.dir + "/benchmark.db";
    try {
      io::AtomicFileSet staged(db);
      std::vector<std::string> argv = {stats};
      argv.insert(argv.end(), logs.begin(), logs.end());
      argv.push_back("-d");
      argv.push_back(staged.stagedPath());
      const study::ChildResult r = study::runChildProcess(argv);
      if (!r.ok()) {
        std::cerr << "ezlift montecarlo summary: ompl_benchmark_statistics failed (" << r.describe() << "); no database written\n";
      } else {
        staged.commit();
        outputs += ", " + db;
      }
    } catch (const InputError& e) {
      std::cerr << "ezlift montecarlo summary: " << e.what() << "; no database written\n";
    }
  } else if (!o.quiet) {
    std::cerr << "ezlift montecarlo summary: ompl_benchmark_statistics not found (Debian package ompl-demos): no Planner Arena database\n";
  }
  // The Monte Carlo plots of `ezlift figures` (matplotlib), when there is something to plot.
  if (!trials.empty()) {
    FiguresOptions figures;
    figures.montecarlo = o.dir;
    figures.out = o.dir + "/figures";
    figures.quiet = true;
    int code = kExitInternal;
    try {
      code = runFigures(figures);
    } catch (const std::exception& e) {
      std::cerr << "ezlift montecarlo summary: no plots: " << e.what() << "\n";
    }
    if (code == kExitOk) {
      outputs += ", " + figures.out + "/montecarlo.{png,svg}";
    } else if (!o.quiet) {
      std::cerr << "ezlift montecarlo summary: no Monte Carlo plots ("
                << (code == kExitMissingDependency ? "matplotlib missing: install python3-matplotlib" : "ezlift figures failed")
                << ")\n";
    }
  }
  if (!o.quiet) std::cerr << "ezlift montecarlo summary: wrote " << outputs << "\n";
  return kExitOk;
}

}  // namespace ezlift::cli
