#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "ezlift/geometry/checker_kind.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/path_risk.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/io/text_file.h"
#include "ezlift/meshes/checker_factory.h"
#include "ezlift/meshes/mesh_io.h"
#include "ezlift/meshes/mesh_world.h"
#include "ezlift/meshes/zone_meshes.h"
#include "ezlift/planner/path_io.h"
#include "ezlift/planner/path_record_check.h"
#include "ezlift/planner/plan.h"
#include "ezlift/planner/plan_option_names.h"
#include "ezlift/planner/risk_level.h"

namespace ezlift::cli {

namespace fs = std::filesystem;

namespace {

std::vector<planner::PlannerParam> parseParams(const std::vector<std::string>& raw) {
  std::vector<planner::PlannerParam> out;
  for (const auto& p : raw) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError("<argument>", "--param", "expected name=value, got '" + p + "'");
    }
    out.emplace_back(p.substr(0, eq), p.substr(eq + 1));
  }
  return out;
}

// planPath's errors name PlanOptions' fields; the command line's name its flags.
const planner::PlanOptionNames kPlanFlags = {{"PlanOptions::planner", "--planner"},
                                             {"PlanOptions::params", "--param"},
                                             {"PlanOptions::time_budget_s", "--time"},
                                             {"PlanOptions::iterations", "--iterations"},
                                             {"PlanOptions::threads", "--threads"}};

std::string formatMargin(double m) { return std::isfinite(m) ? std::to_string(m) : std::string("inf"); }

}  // namespace

int runPlan(const PlanCommandOptions& o) {
  const geometry::CheckerKind checker_kind = geometry::parseCheckerKind(o.checker, "<argument>", "--checker");
  if (!o.iterations && !(std::isfinite(o.time_s) && o.time_s > 0.0 && o.time_s <= 1e6)) {
    throw InputError("<argument>", "--time", "must be a number of seconds in (0, 1e6]");
  }
  if (!std::isfinite(o.max_error) || o.max_error <= 0.0) {
    throw InputError("<argument>", "--max-error", "must be a finite number > 0");
  }
  // Every output is checked before the planning budget is spent, each error naming its option.
  std::vector<NamedOutput> outputs;
  if (o.output) {
    (void)io::checkOutputFile(*o.output, "--output");
    outputs.push_back({"--output", *o.output});
  }
  if (o.mesh_output) {
    if (meshes::checkMeshOutput(*o.mesh_output, "--mesh-output") == meshes::MeshFormat::Gltf2) {
      outputs.push_back({"--mesh-output", *o.mesh_output});
      outputs.push_back({"--mesh-output", fs::path(*o.mesh_output).replace_extension(".bin").string()});
    } else {
      outputs.push_back({"--mesh-output", *o.mesh_output});
    }
  }
  if (o.figure) {
    for (const auto& f : checkFigureOutput(*o.figure)) outputs.push_back({"--figure", f});
  }
  if (o.view) {
    checkViewOutput(*o.view, "--view");
    outputs.push_back({"--view", *o.view});
  }
  requireDistinctOutputs(outputs);
  if (o.scenario) requireOutputsAreNotInputs(outputs, {{"--scenario", *o.scenario}});
  const std::string source = o.scenario.value_or("<default>");
  const geometry::Scenario scenario = o.scenario ? geometry::loadScenario(*o.scenario) : geometry::defaultScenario();
  planner::requireFreeEndpoints(scenario, source);
  // The level of caution: the planner and its checker see the zones scaled to it; the path
  // file's risk block is measured against the nominal zones.
  planner::RiskLevel level;
  level.range_scale = o.range_scale;
  level.max_risk = o.max_risk;
  const planner::PlanningScenario scaled_scenario =
      planner::planningScenario(scenario, level, source, "--range-scale", "--max-risk");
  const bool scaled = scaled_scenario.scaled;
  const geometry::Scenario& planning = scaled_scenario.scenario;
  if (o.view) checkViewScenario(scenario, source, ViewOptions{}.mesh_max_error);

  planner::PlanOptions opt;
  opt.planner = o.planner;
  opt.params = parseParams(o.params);
  opt.time_budget_s = o.time_s;
  opt.iterations = o.iterations;
  opt.seed = o.seed;
  opt.threads = o.threads;
  opt.motion_validation = o.baseline ? planner::MotionValidation::kDiscrete : planner::MotionValidation::kPieces;

  // An export writes one mesh per zone (checked before the checker is built); the world holds one
  // per distinct zone shape (makeChecker's guard).
  if (o.mesh_output) meshes::requireMeshableZones(scenario.zones, {o.max_error}, source);
  const std::unique_ptr<geometry::CollisionChecker> checker = meshes::makeChecker(
      checker_kind, planning.zones, planning.domain, meshes::MeshWorldOptions{o.max_error}, source, "--max-error");
  const auto* world = dynamic_cast<const meshes::MeshWorld*>(checker.get());  // null unless kMesh
  const geometry::CollisionChecker& used = *checker;
  planner::PlanResult result = planner::planPathWithOptionNames(planning, used, opt, kPlanFlags);

  const planner::PathRecord record = planner::makeRiskLevelRecord(result, scenario, opt, level);
  if (o.output) {
    try {
      planner::savePathRecord(record, *o.output);
    } catch (const InputError& e) {
      throw InputError(e.file(), "--output", e.reason());
    }
  }
  if (o.mesh_output) {
    std::vector<meshes::NamedMesh> all;
    if (world && !scaled) {
      for (std::size_t i = 0; i < world->obstacleCount(); ++i) all.push_back({world->obstacleName(i), world->obstacleMesh(i)});
    } else {
      all = meshes::meshZones(scenario.zones, {o.max_error});
    }
    std::optional<meshes::PathGeometry> path_geometry;
    if (result.solved) {
      meshes::PathGeometry g;
      for (const auto& s : result.path.sample(0.005)) g.points.emplace_back(s.x, s.y, s.psi);
      path_geometry = g;
    }
    try {
      meshes::exportMeshes(*o.mesh_output, all, path_geometry);
    } catch (const InputError& e) {
      throw InputError(e.file(), "--mesh-output", e.reason());  // exportMeshes names --output
    }
  }
  if (o.figure) {
    // The plan view of the scenario and, when solved, the path; a no_solution plan still draws
    // the scenario. A figure failure (e.g. matplotlib missing) is the command's exit code.
    const int code = drawPlanFigure(*o.figure, scenario, record);
    if (code != kExitOk) return code;
  }
  if (o.view) {
    // The interactive page of the plan (no path when none was found), as `ezlift view` writes it.
    std::vector<NamedPathRecord> shown;
    if (result.solved) shown.push_back({o.output ? std::filesystem::path(*o.output).stem().string() : std::string("plan"), &record});
    const int code = writeViewPage(*o.view, scenario, source, shown, ViewOptions{}.mesh_max_error, "ezlift plan: " + o.planner);
    if (code != kExitOk) return code;
  }
  if (!o.quiet) {
    std::cerr << "ezlift plan: " << (result.solved ? "solved" : "no_solution");
    if (result.solved) std::cerr << ", length " << result.length << " LU";
    if (result.solved && record.risk) {
      std::cerr << ", margin " << formatMargin(record.risk->margin);
      if (record.risk->engagement_probability) std::cerr << ", P " << *record.risk->engagement_probability;
    }
    std::cerr << " (" << o.planner;
    if (result.threads > 1) std::cerr << " on " << result.threads << " threads";  // the default: all hardware threads
    std::cerr << ", " << used.name() << " checker, "
              // The time actually spent, then the budget (a planner may stop early: at its first
              // solution or an exhausted search).
              << std::to_string(result.planning_s) << " s spent of "
              << (o.iterations ? std::to_string(result.iterations) + "/" + std::to_string(*o.iterations) + " iterations"
                               : "a " + std::to_string(o.time_s) + " s budget")
              << ", first solution " << (result.first_solution_s ? std::to_string(*result.first_solution_s) + " s" : "none")
              << ", " << result.state_checks << " state / " << result.motion_checks << " motion checks)";
    if (!result.solved) std::cerr << ": " << result.message;
    if (o.output) std::cerr << " -> " << *o.output;
    if (o.figure) std::cerr << ", plan view -> " << *o.figure;
    if (o.view) std::cerr << ", page -> " << *o.view;
    std::cerr << "\n";
  }
  return result.solved ? kExitOk : kExitNoSolution;
}

int runVerify(const VerifyOptions& o) {
  const geometry::Scenario scenario = o.scenario ? geometry::loadScenario(*o.scenario) : geometry::defaultScenario();
  const planner::PathRecord record = planner::loadPathRecord(o.path);
  if (record.status != "solved") {
    throw InputError(o.path, "status", "the path file holds no path (status \"" + record.status + "\")");
  }
  // The control sequence and every other field the file states (length, waypoints, goal, ...).
  const geometry::VerificationReport report = planner::verifyPathRecord(record, scenario);
  if (report.valid) {
    if (!o.quiet) {
      const geometry::PathRisk risk = geometry::computePathRisk(scenario, record.path);
      std::cerr << "ezlift verify: valid, length " << report.length << " LU, margin " << formatMargin(risk.margin);
      if (!risk.zone_margins.empty()) {
        const auto it = std::min_element(risk.zone_margins.begin(), risk.zone_margins.end());
        std::cerr << " (zone " << (it - risk.zone_margins.begin()) << ")";
      }
      if (risk.engagement_probability) std::cerr << ", engagement probability " << *risk.engagement_probability;
      std::cerr << "\n";
    }
    return kExitOk;
  }
  for (const auto& p : report.problems) std::cerr << "ezlift verify: " << o.path << ": " << p << "\n";
  if (report.problem_count > report.problems.size()) {
    std::cerr << "ezlift verify: " << o.path << ": ... and " << report.problem_count - report.problems.size()
              << " more problems (" << report.problem_count << " in all)\n";
  }
  return kExitInvalidPath;
}

}  // namespace ezlift::cli
