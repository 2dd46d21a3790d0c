// ezlift risk: the length-versus-risk trade-off sweep (study/risk_sweep.h) and its figure.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "decimal_list.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/study/risk_sweep.h"

namespace ezlift::cli {
namespace {

std::vector<double> parseLevels(const std::string& text, const std::string& flag) {
  return parseDecimalList(text, flag, "expected a comma-separated list of decimal numbers");
}

}  // namespace

int runRisk(const RiskCommandOptions& o) {
  if (o.scales.has_value() == o.max_risks.has_value()) {
    throw InputError("<argument>", "--scales", "give exactly one of --scales S1,S2,... and --max-risks E1,E2,...");
  }
  study::RiskSweepOptions s;
  s.kind = o.scales ? study::RiskSweepKind::kScales : study::RiskSweepKind::kMaxRisks;
  s.levels = o.scales ? parseLevels(*o.scales, "--scales") : parseLevels(*o.max_risks, "--max-risks");
  s.planner = o.planner;
  s.checker = o.checker;
  s.mesh_max_error = o.max_error;
  s.time_s = o.time_s;
  s.runs = o.runs;
  s.jobs = o.jobs;
  s.seed = o.seed;
  s.out_dir = o.out;
  s.scenario_source = o.scenario.value_or("<default>");
  s.scenario = o.scenario ? geometry::loadScenario(*o.scenario) : geometry::defaultScenario();
  const study::RiskSweepResult r = study::runRiskSweep(s, [&](const std::string& line) {
    if (!o.quiet) std::cerr << "ezlift risk: " << line << "\n";
  });
  for (const auto& [a, b] : r.non_monotone) {
    std::cerr << "ezlift risk: note: level " << r.levels[a].level << " (length " << r.levels[a].length
              << ") is longer than the stricter level " << r.levels[b].level << " (length " << r.levels[b].length
              << "): its runs fell short of its optimum (try more --runs or a longer --time)\n";
  }
  std::size_t solved = 0;
  for (const auto& l : r.levels) solved += l.solved ? 1 : 0;
  if (!o.no_figure && solved > 0) {
    const std::string stem = (std::filesystem::path(o.out) / "risk_front").string();
    const int code = runFigureScript({"risk", "--sweep", o.out, "--output", stem + ".png"});
    if (code != kExitOk) return code;
  }
  if (!o.quiet) {
    std::cerr << "ezlift risk: " << solved << "/" << r.levels.size() << " levels solved"
              << (r.resumed_levels ? " (" + std::to_string(r.resumed_levels) + " resumed)" : std::string())
              << ", Pareto front of " << r.pareto_front.size() << " -> " << o.out << "/pareto.json"
              << (o.no_figure || solved == 0 ? "" : ", figure risk_front.png") << "\n";
  }
  return solved > 0 ? kExitOk : kExitNoSolution;
}

}  // namespace ezlift::cli
