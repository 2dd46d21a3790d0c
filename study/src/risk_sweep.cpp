#include "ezlift/study/risk_sweep.h"

#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "ezlift/io/input_error.h"
#include "ezlift/geometry/checker_kind.h"
#include "ezlift/geometry/scaled_range.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/io/atomic_file.h"
#include "ezlift/io/strict_json.h"
#include "ezlift/io/text_file.h"
#include "ezlift/study/child_process.h"
#include "ezlift/planner/path_io.h"
#include "ezlift/planner/path_record_check.h"
#include "ezlift/planner/planner_kind.h"
#include "ezlift/planner/risk_level.h"
#include "ezlift/study/trials_file.h"

namespace ezlift::study {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// The shortest decimal text that reads back as `v` (0.8, not 0.80000000000000004).
std::string exact(double v) {
  char buf[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string levelName(RiskSweepKind kind, double level) {
  return (kind == RiskSweepKind::kScales ? "scale " : "max risk ") + exact(level);
}

Json numberOrNull(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

void validate(const RiskSweepOptions& o) {
  const std::string flag = o.kind == RiskSweepKind::kScales ? "--scales" : "--max-risks";
  if (o.levels.empty() || o.levels.size() > 1000) throw InputError("<argument>", flag, "give 1 to 1000 levels");
  std::set<double> seen;
  for (const double v : o.levels) {
    if (o.kind == RiskSweepKind::kScales && !(std::isfinite(v) && v > 0.0 && v <= 1e6)) {
      throw InputError("<argument>", flag, "every scale must be a finite number in (0, 1e6], got " + exact(v));
    }
    if (o.kind == RiskSweepKind::kMaxRisks && !(v > 0.0 && v < 1.0)) {
      throw InputError("<argument>", flag, "every bound must be in (0, 1), got " + exact(v));
    }
    if (!seen.insert(v).second) throw InputError("<argument>", flag, "level " + exact(v) + " is given twice");
  }
  if (o.runs < 1 || o.runs > 1000) throw InputError("<argument>", "--runs", "must be in [1, 1000]");
  if (o.jobs < 1 || o.jobs > 256) throw InputError("<argument>", "--jobs", "must be in [1, 256]");
  if (!(std::isfinite(o.time_s) && o.time_s > 0.0 && o.time_s <= 1e6)) {
    throw InputError("<argument>", "--time", "must be a number of seconds in (0, 1e6]");
  }
  (void)geometry::parseCheckerKind(o.checker, "<argument>", "--checker");
  if (!(std::isfinite(o.mesh_max_error) && o.mesh_max_error > 0.0)) {
    throw InputError("<argument>", "--max-error", "must be a finite number > 0");
  }
  if (!planner::findPlannerKind(o.planner)) {
    throw InputError("<argument>", "--planner", "unknown planner '" + o.planner + "'");
  }
  if (o.out_dir.empty()) throw InputError("<argument>", "--out", "empty directory name");
  // Every level must be plannable (e.g. --max-risks needs an uncertain zone): checked up front.
  for (const double v : o.levels) {
    planner::RiskLevel level;
    if (o.kind == RiskSweepKind::kScales) level.range_scale = v; else level.max_risk = v;
    (void)planner::planningScales(o.scenario, level, o.scenario_source, flag, flag);
  }
}

/// Creates DIR (its parent must exist) or accepts an existing directory.
void makeDirectory(const std::string& dir, const std::string& field) {
  if (::mkdir(dir.c_str(), 0777) == 0) return;
  const int err = errno;
  struct stat st {};
  if (err == EEXIST && ::lstat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return;
  if (err == EEXIST) throw InputError(dir, field, "exists and is not a directory");
  throw InputError(dir, field, std::string("cannot create the directory: ") + std::strerror(err));
}

Json protocolJson(const RiskSweepOptions& o) {
  Json levels = Json::array();
  for (const double v : o.levels) levels.push_back(v);
  return {{"kind", riskSweepKindName(o.kind)}, {"levels", levels}, {"planner", o.planner},
          {"checker", o.checker}, {"mesh_max_error", o.mesh_max_error}, {"time_s", o.time_s},
          {"runs", o.runs}, {"seed", o.seed}};
}

/// Writes `text` to `path` unless the file exists; an existing file must hold the same text.
void writeOrMatch(const std::string& path, const std::string& text, const std::string& what) {
  std::error_code ec;
  if (fs::exists(fs::symlink_status(path, ec))) {
    const std::string old = io::readTextFile(path);
    if (old != text) {
      throw InputError(path, "(file)", "this directory holds a sweep with another " + what +
                                           " (use a new --out directory, or the same options to resume)");
    }
    return;
  }
  io::writeFileAtomically(path, text);
}

RiskLevelOutcome outcomeFromLine(const std::string& line, const std::string& source) {
  auto bad = [&](const std::string& field) {
    return InputError(source, field, "malformed level record (the file was edited or damaged)");
  };
  // The strict reader (a duplicate key or a number beyond a double is damage too); any of its
  // errors is reported as the damaged record it is.
  Json j;
  try {
    j = io::parseStrictJson(line, source);
  } catch (const InputError&) {
    throw bad("(line)");
  }
  if (!j.is_object()) throw bad("(line)");
  RiskLevelOutcome o;
  try {
    o.index = j.at("index").get<std::size_t>();
    o.level = j.at("level").get<double>();
    o.solved = j.at("solved").get<bool>();
    o.runs_solved = j.at("runs_solved").get<int>();
    o.seconds = j.at("seconds").get<double>();
    if (o.solved) {
      o.length = j.at("length").get<double>();
      o.margin = j.at("margin").is_null() ? kInf : j.at("margin").get<double>();
      if (!j.at("engagement_probability").is_null()) o.engagement_probability = j.at("engagement_probability").get<double>();
      o.path_file = j.at("path_file").get<std::string>();
    }
  } catch (const Json::exception&) {
    throw bad("(line)");
  }
  return o;
}

std::string outcomeLine(const RiskLevelOutcome& o) {
  Json j{{"index", o.index}, {"level", o.level}, {"solved", o.solved}, {"runs_solved", o.runs_solved},
         {"seconds", o.seconds}};
  j["length"] = o.solved ? Json(o.length) : Json(nullptr);
  j["margin"] = o.solved ? numberOrNull(o.margin) : Json(nullptr);
  j["engagement_probability"] = o.engagement_probability ? Json(*o.engagement_probability) : Json(nullptr);
  j["path_file"] = o.solved ? Json(o.path_file) : Json(nullptr);
  return j.dump();
}

/// How strict a level is (larger = more cautious).
double strictness(RiskSweepKind kind, double level) { return kind == RiskSweepKind::kScales ? level : -level; }

std::vector<std::pair<std::size_t, std::size_t>> nonMonotone(const std::vector<RiskLevelOutcome>& levels,
                                                             RiskSweepKind kind) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const auto& a : levels) {
    if (!a.solved) continue;
    const RiskLevelOutcome* shortest = nullptr;
    for (const auto& b : levels) {
      if (!b.solved || !(strictness(kind, b.level) > strictness(kind, a.level))) continue;
      if (b.length < a.length * (1.0 - 1e-9) && (!shortest || b.length < shortest->length)) shortest = &b;
    }
    if (shortest) out.emplace_back(a.index, shortest->index);
  }
  return out;
}

std::string paretoCsv(const RiskSweepResult& r, RiskSweepKind kind) {
  std::ostringstream out;
  out << (kind == RiskSweepKind::kScales ? "scale" : "max_risk")
      << ",solved,length,margin,engagement_probability,path_file,runs_solved,seconds,pareto\n";
  for (const auto& o : r.levels) {
    const bool front = std::find(r.pareto_front.begin(), r.pareto_front.end(), o.index) != r.pareto_front.end();
    out << exact(o.level) << "," << (o.solved ? "true" : "false") << ",";
    if (o.solved) {
      out << exact(o.length) << "," << (std::isfinite(o.margin) ? exact(o.margin) : "inf") << ","
          << (o.engagement_probability ? exact(*o.engagement_probability) : "") << "," << o.path_file;
    } else {
      out << ",,,";
    }
    out << "," << o.runs_solved << "," << exact(o.seconds) << "," << (front ? "true" : "false") << "\n";
  }
  return out.str();
}

std::string paretoJson(const RiskSweepResult& r, const RiskSweepOptions& o) {
  Json j{{"kind", riskSweepKindName(o.kind)}, {"planner", o.planner}, {"checker", o.checker},
         {"time_s", o.time_s}, {"runs", o.runs}, {"seed", o.seed}, {"scenario", "scenario.json"}};
  j["levels"] = Json::array();
  for (const auto& l : r.levels) {
    Json e = Json::parse(outcomeLine(l));
    e.erase("index");
    e["pareto"] = std::find(r.pareto_front.begin(), r.pareto_front.end(), l.index) != r.pareto_front.end();
    j["levels"].push_back(e);
  }
  j["pareto_front"] = r.pareto_front;
  j["non_monotone"] = Json::array();
  for (const auto& [a, b] : r.non_monotone) {
    j["non_monotone"].push_back({{"level", r.levels[a].level}, {"length", r.levels[a].length},
                                 {"stricter_level", r.levels[b].level}, {"stricter_length", r.levels[b].length}});
  }
  return j.dump(1) + "\n";
}

}  // namespace

std::string riskSweepKindName(RiskSweepKind kind) { return kind == RiskSweepKind::kScales ? "scales" : "max_risks"; }

std::vector<std::size_t> riskParetoFront(const std::vector<RiskLevelOutcome>& levels, RiskSweepKind kind) {
  // Objectives, both minimised: length, and "risk" = 1/margin (scales) or P (max risks).
  auto risk = [&](const RiskLevelOutcome& o) {
    if (kind == RiskSweepKind::kScales) return std::isfinite(o.margin) ? 1.0 / o.margin : 0.0;
    return o.engagement_probability.value_or(0.0);
  };
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const auto& a = levels[i];
    if (!a.solved) continue;
    bool dominated = false;
    for (const auto& b : levels) {
      if (&b == &a || !b.solved) continue;
      const bool no_worse = b.length <= a.length && risk(b) <= risk(a);
      const bool better = b.length < a.length || risk(b) < risk(a);
      if (no_worse && better) { dominated = true; break; }
    }
    if (!dominated) front.push_back(i);
  }
  return front;
}

RiskSweepResult runRiskSweep(const RiskSweepOptions& o, const std::function<void(const std::string&)>& progress) {
  validate(o);
  const std::string dir = o.out_dir;
  makeDirectory(dir, "--out");
  const DirectoryLock lock(dir);  // before anything is written
  const fs::path d(dir);
  writeOrMatch((d / "sweep.json").string(), protocolJson(o).dump(1) + "\n", "protocol (levels, planner, checker, time, runs or seed)");
  const std::string scenario_file = (d / "scenario.json").string();
  writeOrMatch(scenario_file, geometry::scenarioToJson(o.scenario), "scenario");
  makeDirectory((d / "runs").string(), "--out");
  const std::string exe = o.ezlift_executable.empty() ? currentExecutable() : o.ezlift_executable;

  RiskSweepResult result;
  result.levels.resize(o.levels.size());
  std::vector<bool> done(o.levels.size(), false);
  const std::string levels_file = (d / "levels.jsonl").string();
  TrialsFileAppender appender(levels_file);
  for (const std::string& line : appender.existing().lines) {
    RiskLevelOutcome out = outcomeFromLine(line, levels_file);
    if (out.index >= o.levels.size() || out.level != o.levels[out.index]) {
      throw InputError(levels_file, "level", "a record for a level this sweep does not have");
    }
    result.levels[out.index] = out;
    if (!done[out.index]) ++result.resumed_levels;
    done[out.index] = true;
  }

  auto runFile = [&](std::size_t i, int k) {
    return (d / "runs" / ("level_" + std::to_string(i) + "_run_" + std::to_string(k) + ".json")).string();
  };
  struct Task { std::size_t level; int run; };
  std::vector<Task> tasks;
  std::vector<int> remaining(o.levels.size(), 0);
  std::vector<std::optional<Clock::time_point>> level_start(o.levels.size());  // its first run's start
  for (std::size_t i = 0; i < o.levels.size(); ++i) {
    if (done[i]) continue;
    for (int k = 0; k < o.runs; ++k) {
      std::error_code ec;
      if (fs::exists(runFile(i, k), ec)) continue;  // a finished run (plan --output writes atomically)
      tasks.push_back({i, k});
      ++remaining[i];
    }
  }

  std::mutex mutex;
  std::exception_ptr failure;  // the first error of any worker: the sweep stops and rethrows it
  std::size_t next = 0, finished_levels = result.resumed_levels;
  auto finalizeLevel = [&](std::size_t i, double seconds) {  // with the mutex held
    RiskLevelOutcome out;
    out.index = i;
    out.level = o.levels[i];
    out.seconds = seconds;
    std::optional<planner::PathRecord> best;
    // Verified against the zones it was planned for (below scale 1 a path may enter the nominal
    // zones: that is the risk the level accepts, and its margin below 1 says so).
    planner::RiskLevel level;
    if (o.kind == RiskSweepKind::kScales) level.range_scale = o.levels[i]; else level.max_risk = o.levels[i];
    const geometry::Scenario planned = geometry::scaleZoneRanges(o.scenario, planner::planningScales(o.scenario, level));
    for (int k = 0; k < o.runs; ++k) {
      planner::PathRecord rec = planner::loadPathRecord(runFile(i, k));
      if (rec.status != "solved") continue;
      if (!planner::verifyPathRecord(rec, planned).valid) continue;
      if (!rec.risk) continue;
      if (o.kind == RiskSweepKind::kMaxRisks &&
          !(rec.risk->engagement_probability && *rec.risk->engagement_probability <= o.levels[i])) continue;
      ++out.runs_solved;
      if (!best || rec.path.length() < best->path.length()) best = std::move(rec);
    }
    if (best) {
      out.solved = true;
      out.length = best->path.length();
      out.margin = best->risk->margin;
      out.engagement_probability = best->risk->engagement_probability;
      out.path_file = "level_" + std::to_string(i) + ".json";
      planner::savePathRecord(*best, (d / out.path_file).string());
    }
    appender.append(outcomeLine(out));
    result.levels[i] = out;
    done[i] = true;
    ++finished_levels;
    if (progress) {
      std::ostringstream line;
      line << "level " << finished_levels << "/" << o.levels.size() << " (" << levelName(o.kind, out.level) << "): ";
      if (out.solved) {
        line << "length " << out.length << " LU, margin " << out.margin;
        if (out.engagement_probability) line << ", P " << *out.engagement_probability;
      } else {
        line << "no verified path";
      }
      line << " (" << out.runs_solved << "/" << o.runs << " runs, " << seconds << " s)";
      progress(line.str());
    }
  };
  // Levels whose runs were all finished before a kill: finalise them now.
  for (std::size_t i = 0; i < o.levels.size(); ++i) {
    if (!done[i] && remaining[i] == 0) finalizeLevel(i, 0.0);
  }

  auto worker = [&] {
    for (;;) {
      Task t;
      {
        std::lock_guard<std::mutex> lk(mutex);
        if (next >= tasks.size() || failure) return;
        t = tasks[next++];
        if (!level_start[t.level]) level_start[t.level] = Clock::now();
      }
      std::vector<std::string> argv{exe, "plan", "--scenario", scenario_file, "--planner", o.planner,
                                    "--checker", o.checker, "--time", exact(o.time_s),
                                    "--seed", std::to_string(static_cast<std::uint64_t>(o.seed) + t.run),
                                    "--output", runFile(t.level, t.run), "--quiet"};
      if (geometry::parseCheckerKind(o.checker) == geometry::CheckerKind::kMesh) argv.insert(argv.end(), {"--max-error", exact(o.mesh_max_error)});
      argv.insert(argv.end(), {o.kind == RiskSweepKind::kScales ? "--range-scale" : "--max-risk", exact(o.levels[t.level])});
      ChildResult child;
      try {
        child = runChildProcess(argv);
      } catch (...) {
        std::lock_guard<std::mutex> lk(mutex);
        if (!failure) failure = std::current_exception();
        return;
      }
      std::lock_guard<std::mutex> lk(mutex);
      if (!(child.exit_code == 0 || child.exit_code == 3)) {
        if (!failure) {
          failure = std::make_exception_ptr(std::runtime_error(
              "risk sweep: " + levelName(o.kind, o.levels[t.level]) + ", run " + std::to_string(t.run) +
              ": ezlift plan " + child.describe() +
              (child.err.empty() ? "" : ": " + child.err.substr(0, child.err.find('\n')))));
        }
        return;
      }
      if (progress) {
        progress("run " + std::to_string(t.run + 1) + "/" + std::to_string(o.runs) + " of " +
                 levelName(o.kind, o.levels[t.level]) + (child.exit_code == 0 ? ": solved" : ": no solution"));
      }
      if (--remaining[t.level] == 0) {
        try {
          finalizeLevel(t.level, std::chrono::duration<double>(Clock::now() - *level_start[t.level]).count());
        } catch (...) {
          if (!failure) failure = std::current_exception();
          return;
        }
      }
    }
  };
  std::vector<std::thread> pool;
  const int n = std::min<int>(o.jobs, static_cast<int>(std::max<std::size_t>(tasks.size(), 1)));
  for (int j = 0; j < n; ++j) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);

  result.pareto_front = riskParetoFront(result.levels, o.kind);
  result.non_monotone = nonMonotone(result.levels, o.kind);
  io::writeFileAtomically((d / "pareto.json").string(), paretoJson(result, o));
  io::writeFileAtomically((d / "pareto.csv").string(), paretoCsv(result, o.kind));
  return result;
}

}  // namespace ezlift::study
