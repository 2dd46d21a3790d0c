#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.h"
#include "decimal_list.h"
#include "ezlift/compare/checker_comparison.h"
#include "ezlift/compare/comparison_report.h"
#include "ezlift/compare/plan_comparison.h"
#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/io/atomic_file.h"
#include "ezlift/io/text_file.h"
#include "ezlift/meshes/checker_factory.h"
#include "ezlift/meshes/mesh_io.h"
#include "ezlift/planner/plan.h"
#include "ezlift/study/plan_comparison.h"

namespace ezlift::cli {

namespace {

// "1e-2,1e-3" → {0.01, 0.001}; every item a decimal number, finite and > 0.
std::vector<double> parseMaxErrors(const std::string& text) {
  const std::string reason = "expected a comma-separated list of finite numbers > 0";
  const std::vector<double> out = parseDecimalList(text, "--max-error", reason);
  for (double v : out) {
    if (!std::isfinite(v) || v <= 0.0) throw InputError("<argument>", "--max-error", reason + ", got '" + text + "'");
  }
  if (out.size() > 32) throw InputError("<argument>", "--max-error", "at most 32 values");
  return out;
}

bool g_quiet = false;
void progress(const std::string& line) {
  if (!g_quiet) std::cerr << "ezlift compare: " << line << "\n";
}

}  // namespace

int runCompare(const CompareCommandOptions& o) {
  compare::CompareOptions options;
  options.max_errors = parseMaxErrors(o.max_error);
  options.states = o.states;
  options.motions = o.motions;
  options.seed = o.seed;
  options.max_motion_length = o.max_length;
  options.seam_fraction = o.seam_fraction;
  compare::validateCompareOptions(options);
  compare::PlanCompareOptions plan_options;
  plan_options.planner = o.planner;
  plan_options.time_s = o.time_s;
  plan_options.iterations = o.iterations;
  plan_options.runs = o.runs;
  plan_options.first_seed = static_cast<std::uint32_t>(o.seed);
  if (o.plan) {
    study::validatePlanCompareOptions(plan_options);
    if (o.seed > 0xffffffffull) throw InputError("<argument>", "--seed", "must fit 32 bits with --plan");
  }
  // Fails early (before minutes of work) when the report could not be written.
  if (o.output) {
    (void)io::checkOutputFile(*o.output, "--output");
    std::vector<NamedOutput> inputs;
    if (o.scenario) inputs.push_back({"--scenario", *o.scenario});
    if (o.meshes) inputs.push_back({"--meshes", *o.meshes});
    requireOutputsAreNotInputs({{"--output", *o.output}}, inputs);
  }
  g_quiet = o.quiet;

  compare::ComparisonReport report;
  report.scenario = o.scenario.value_or("<default>");
  const geometry::Scenario scenario = o.scenario ? geometry::loadScenario(*o.scenario) : geometry::defaultScenario();
  if (o.plan) planner::requireFreeEndpoints(scenario, report.scenario);
  report.options = options;
  report.timer_overhead_ns = compare::timerOverheadNs();
  // The meshes compared: ezlift's conservative ones, or (--meshes) the file's, mesh i for zone i.
  std::optional<compare::MeshWorldBuilder> given;
  if (o.meshes) {
    given = compare::givenMeshWorlds(meshes::importMeshes(*o.meshes), *o.meshes);
    report.meshes = *o.meshes;
  }
  report.entries = given ? compare::compareCheckers(scenario, options, *given, &progress)
                         : compare::compareCheckers(scenario, options, &progress);

  if (o.plan) {
    compare::PlanSection section;
    section.options = plan_options;
    const geometry::AnalyticChecker analytic(scenario.zones, scenario.domain);
    section.checkers.push_back(study::planRuns(scenario, analytic, plan_options));
    progress("planned with the analytic checker");
    for (double max_error : options.max_errors) {
      meshes::MeshWorldOptions world_options;
      world_options.max_error = max_error;
      const auto world = given ? (*given)(scenario.zones, scenario.domain, world_options)
                               : meshes::makeMeshWorld(scenario.zones, scenario.domain, world_options, report.scenario);
      section.checkers.push_back(study::planRuns(scenario, *world, plan_options, max_error));
      std::ostringstream msg;
      msg << "planned with the mesh checker at max_error " << max_error;
      progress(msg.str());
    }
    report.plan = std::move(section);
  }

  // The verdict is the library's; the exit code that says it is the command line's.
  const int code = report.meshMissedNothing() ? kExitOk : kExitDisagreement;
  if (o.output) io::writeFileAtomically(*o.output, compare::reportToJson(report, code));
  std::cout << compare::reportToText(report, code);
  if (o.output && !o.quiet) std::cerr << "ezlift compare: report -> " << *o.output << "\n";
  return code;
}

}  // namespace ezlift::cli
