// The `ezlift` command line: argument parsing only. Everything it does is library API; the run
// functions in commands.h call it. Exit codes: see exit_code.h and docs/cli.md.
#include <cstdint>
#include <exception>
#include <iostream>
#include <limits>
#include <string>

#include <CLI/CLI.hpp>
#include <ompl/util/Console.h>

#include "commands.h"
#include "decimal_list.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/termination_cleanup.h"
#include "ezlift/meshes/triangle_mesh.h"
#include "ezlift/planner/planner_kind.h"

#ifndef EZLIFT_VERSION
#define EZLIFT_VERSION "unknown"
#endif

namespace {

/// Unsigned integer options: CLI11 2.1 reads "-1" as 2^64 − 1 and saturates out-of-range values,
/// so the text is checked first (digits only, at most `max`).
CLI::Validator unsignedBetween(std::uint64_t min, std::uint64_t max) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        const std::string err =
            "must be an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got '" + text + "'";
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return err;
        std::uint64_t v = 0;
        for (char c : text) {
          const auto digit = static_cast<std::uint64_t>(c - '0');
          if (v > (max - digit) / 10) return err;
          v = v * 10 + digit;
        }
        return v < min ? err : std::string();
      },
      "UINT");
}
CLI::Validator unsignedUpTo(std::uint64_t max) { return unsignedBetween(0, max); }

/// A number in plain decimal notation (CLI11 also reads hex such as 0x10 for a double).
const CLI::Validator kDecimal(
    [](std::string& text) -> std::string {
      return ezlift::cli::isDecimal(text) ? std::string() : "must be a number in decimal notation, got '" + text + "'";
    },
    "");

/// planner::kMaxPlanIterations (plan.h, not included here: it pulls in OMPL), checked when
/// parsing so that compare refuses it before its query work.
constexpr std::uint64_t kMaxIterations = 10000000;
/// planner::kMaxPlanThreads (plan.h), for the same reason.
constexpr std::uint64_t kMaxThreads = 256;

/// Numeric options: CLI11 2.1 reads an empty value as 0.
const CLI::Validator kNonEmpty(
    [](std::string& text) -> std::string { return text.empty() ? std::string("empty value") : std::string(); }, "");

void addCommon(CLI::App& app, bool& quiet) {
  app.set_version_flag("--version", std::string("ezlift ") + EZLIFT_VERSION);
  app.add_flag("-q,--quiet", quiet, "Print nothing on stderr on success");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ezlift;
  CLI::App app{"ezlift: planning a Dubins aircraft through dynamic engagement zones in the lifted space (x, y, psi)",
               "ezlift"};
  app.set_version_flag("--version", std::string("ezlift ") + EZLIFT_VERSION);
  app.require_subcommand(1);
  // OMPL's informational lines would drown the one-line summaries; its errors still show.
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);

  cli::MeshOptions mesh;
  auto* mesh_cmd = app.add_subcommand("mesh", "Mesh every engagement zone of a scenario (twisted cardioids) and export them");
  mesh_cmd->add_option("--scenario", mesh.scenario, "Scenario JSON file (default: the embedded default scenario)");
  mesh_cmd->add_option("-o,--output", mesh.output, "Output mesh file: .obj .stl .ply .gltf .glb")->required();
  mesh_cmd->add_option("--max-error", mesh.max_error, "Mesh tolerance in LU on every heading plane (default 1e-3)")->check(kNonEmpty);
  mesh_cmd->add_option("--obstacle", mesh.obstacles, "Extra closed obstacle mesh to import (repeatable)");
  addCommon(*mesh_cmd, mesh.quiet);

  cli::GenerateOptions gen;
  auto* gen_cmd = app.add_subcommand("generate", "Generate a random scenario with the paper's protocol");
  gen_cmd->add_option("--zones", gen.zones, "Number of zones N (half uniform, half Gaussian at the centre)")
      ->required()
      ->check(unsignedUpTo(std::numeric_limits<int>::max()));
  gen_cmd->add_option("--seed", gen.seed, "Random seed (default 1)")->check(unsignedUpTo(std::numeric_limits<std::uint64_t>::max()));
  gen_cmd->add_option("-o,--output", gen.output, "Output scenario JSON (default: stdout)");
  gen_cmd->add_option("--model", gen.model, "Zone model: cardioid (default, r_max 0.15) or bez");
  gen_cmd->add_option("--pursuer-range", gen.pursuer_range, "--model bez: pursuer range R in LU (default 0.1)")->check(kDecimal);
  gen_cmd->add_option("--speed-ratio", gen.speed_ratio, "--model bez: speed ratio mu = v_aircraft / v_pursuer in (0, 1) (default 0.5)")->check(kDecimal);
  gen_cmd->add_option("--capture-radius", gen.capture_radius, "--model bez: capture radius r in LU (default 0)")->check(kDecimal);
  addCommon(*gen_cmd, gen.quiet);

  cli::PlanCommandOptions plan;
  auto* plan_cmd = app.add_subcommand("plan", "Plan a minimum-time path from start to goal around the engagement zones");
  plan_cmd->add_option("--scenario", plan.scenario, "Scenario JSON file (default: the embedded default scenario)");
  plan_cmd->add_option("--planner", plan.planner, planner::plannerHelp());
  plan_cmd->add_option("--checker", plan.checker, "Collision checker: " + geometry::checkerHelp());
  auto* plan_time = plan_cmd->add_option("--time", plan.time_s, "Computation budget in seconds (default 1)")->check(kDecimal);
  plan_cmd->add_option("--iterations", plan.iterations, "Bound by planner iterations instead of time (deterministic for a seed)")
      ->check(unsignedBetween(1, kMaxIterations))
      ->excludes(plan_time);
  plan_cmd->add_option("--seed", plan.seed, "Random seed (default 1)")->check(unsignedUpTo(std::numeric_limits<std::uint32_t>::max()));
  plan_cmd->add_option("--threads", plan.threads,
                       "Independent searches at once, for " + planner::portfolioPlannerNames() +
                           " (default 0: all hardware threads; 1 is reproducible on every machine with --iterations, K for the same K)")
      ->check(unsignedUpTo(kMaxThreads));
  plan_cmd->add_option("--param", plan.params, "Planner parameter name=value, named as in OMPL (repeatable)");
  plan_cmd->add_option("--max-error", plan.max_error, "Mesh tolerance in LU for --checker mesh (default 1e-3)")->check(kNonEmpty);
  plan_cmd->add_option("-o,--output", plan.output, "Write the path JSON here");
  plan_cmd->add_option("--mesh-output", plan.mesh_output, "Also export the zone meshes and the path (.obj .stl .ply .gltf .glb)");
  plan_cmd->add_flag("--baseline", plan.baseline, "The paper's set-up: OMPL's discrete motion validator (not sound)");
  plan_cmd->add_option("--figure", plan.figure, "Also draw the plan view: FILE.png and FILE.svg (matplotlib)");
  plan_cmd->add_option("--view", plan.view, "Also write the interactive page FILE.html (as ezlift view)");
  auto* plan_scale = plan_cmd->add_option("--range-scale", plan.range_scale,
                                          "Plan with every zone range scaled by S > 0 (1.2: 20 % more caution)")
                         ->check(kDecimal);
  plan_cmd->add_option("--max-risk", plan.max_risk,
                       "Plan for an engagement probability <= EPS in (0, 1) (needs zones with range_sigma > 0)")
      ->check(kDecimal)
      ->excludes(plan_scale);
  addCommon(*plan_cmd, plan.quiet);

  cli::VerifyOptions verify;
  auto* verify_cmd = app.add_subcommand("verify", "Verify a path file against a scenario (dynamics, domain, start, goal, zones)");
  verify_cmd->add_option("--scenario", verify.scenario, "Scenario JSON file (default: the embedded default scenario)");
  verify_cmd->add_option("--path", verify.path, "Path JSON file written by ezlift plan")->required();
  addCommon(*verify_cmd, verify.quiet);

  cli::CompareCommandOptions cmp;
  auto* cmp_cmd = app.add_subcommand("compare", "Analytic against mesh collision checking on the same random queries (and plans)");
  cmp_cmd->add_option("--scenario", cmp.scenario, "Scenario JSON file (default: the embedded default scenario)");
  cmp_cmd->add_option("--states", cmp.states, "Number of random states (default 10000)")->check(unsignedUpTo(std::numeric_limits<std::uint64_t>::max()));
  cmp_cmd->add_option("--motions", cmp.motions, "Number of random straight/helical motion pieces (default 10000)")->check(unsignedUpTo(std::numeric_limits<std::uint64_t>::max()));
  cmp_cmd->add_option("--seed", cmp.seed, "Random seed of the queries, and first planning seed with --plan (default 1)");
  cmp_cmd->add_option("--max-error", cmp.max_error, "Mesh tolerance(s) in LU, comma-separated for a sweep, e.g. 1e-2,1e-3,1e-4 (default 1e-3)");
  cmp_cmd->add_option("--max-length", cmp.max_length, "Longest sampled motion piece in LU (default 0.3)");
  cmp_cmd->add_option("--seam-fraction", cmp.seam_fraction, "Fraction of motions drawn across the heading seam on purpose (default 0.125)");
  cmp_cmd->add_option("--meshes", cmp.meshes, "Compare the zone meshes in this file (one per zone, in zone order, e.g. written by ezlift mesh) instead of ezlift's");
  cmp_cmd->add_option("-o,--output", cmp.output, "Write the report JSON here");
  cmp_cmd->add_flag("--plan", cmp.plan, "Also plan with each checker (same seeds) and verify every path");
  cmp_cmd->add_option("--planner", cmp.planner, "Planner for --plan (default rrtstar)");
  auto* cmp_time = cmp_cmd->add_option("--time", cmp.time_s, "Budget per planning run in seconds (default 1)")->check(kDecimal);
  cmp_cmd->add_option("--iterations", cmp.iterations, "Bound each planning run by iterations instead of time")
      ->check(unsignedBetween(1, kMaxIterations))
      ->excludes(cmp_time);
  cmp_cmd->add_option("--runs", cmp.runs, "Planning runs per checker (default 3)");
  addCommon(*cmp_cmd, cmp.quiet);

  cli::MonteCarloOptions mc;
  auto* mc_cmd = app.add_subcommand("montecarlo", "Monte Carlo study (paper Sec. 4): resumable, parallel, sharded; merge; summary");
  mc_cmd->require_subcommand(0, 1);
  mc_cmd->add_option("--zones", mc.zones, "Zone counts N, comma-separated (e.g. 4,8,16,20,24)");
  mc_cmd->add_option("--scenarios", mc.scenarios, "Scenarios M per N (default 50)");
  mc_cmd->add_option("--budgets", mc.budgets, "Budgets, comma-separated, in s (or iterations with --iterations); results keyed as written");
  mc_cmd->add_option("--planners", mc.planners, "Planners, comma-separated; NAME+discrete = OMPL's discrete motion validator (rrtstar+discrete: the paper's baseline); NAME:KEY=VALUE[:KEY=VALUE...] = with planner parameters as plan --param takes them (connect-rrtstar:coarse_astar=0), to compare configurations side by side");
  mc_cmd->add_option("--checkers", mc.checkers, "Checkers, comma-separated: " + geometry::checkerNameList(", ", ", ") + " (default " + geometry::checkerKindName(geometry::kDefaultCheckerKind) + ")");
  mc_cmd->add_option("--seed", mc.seed, "Study seed (default 1): scenario k of size N is the same everywhere");
  mc_cmd->add_option("--filter-budget", mc.filter_budget, "Budget of the feasibility reference run (default 10 s, or 5000 iterations)");
  mc_cmd->add_option("--filter-planner", mc.filter_planner, "Planner of the reference run (default connect-rrtstar, analytic checker)");
  mc_cmd->add_option("--feasibility", mc.feasibility,
                     "Which scenarios the success rates are over: any-solved (default: solved by the reference run or "
                     "by any trial; every trial is planned) or reference (solved by the reference run, the paper's)");
  mc_cmd->add_option("--threads", mc.threads,
                     "Thread counts per trial, comma-separated, a study dimension like --planners (default 1; 0 = all "
                     "hardware threads, stored resolved; K > 1 only with " + planner::portfolioPlannerNames() +
                         "; a K-thread trial takes K of the --jobs cores)");
  mc_cmd->add_flag("--iterations", mc.iterations, "Budgets count planner iterations (deterministic) instead of seconds");
  mc_cmd->add_option("--max-error", mc.max_error, "Mesh tolerance in LU for the mesh checker (default 1e-3)");
  mc_cmd->add_option("--model", mc.model, "Zone model of the scenarios: cardioid (default, r_max 0.15) or bez");
  mc_cmd->add_option("--pursuer-range", mc.pursuer_range, "--model bez: pursuer range R in LU (default 0.1)")->check(kDecimal);
  mc_cmd->add_option("--speed-ratio", mc.speed_ratio, "--model bez: speed ratio mu in (0, 1) (default 0.5)")->check(kDecimal);
  mc_cmd->add_option("--capture-radius", mc.capture_radius, "--model bez: capture radius r in LU (default 0)")->check(kDecimal);
  mc_cmd->add_option("--out", mc.out, "Study directory (created; rerun the same command to resume)");
  mc_cmd->add_option("--jobs", mc.jobs, "Trials run at once, each in its own process (default 1)");
  mc_cmd->add_option("--shard", mc.shard, "Run the deterministic slice i/n of the scenarios (0 <= i < n; default 0/1)");
  mc_cmd->add_flag("--dry-run", mc.dry_run, "Check the arguments and print the study's size; run and write nothing");
  mc_cmd->add_flag("--reference-runs-only", mc.reference_runs_only,
                   "Run only the feasibility reference runs and leave the trials for a later run without this flag "
                   "(decide feasibility on a busy machine, time the trials on an idle one)");
  addCommon(*mc_cmd, mc.quiet);

  cli::MonteCarloMergeOptions merge;
  auto* merge_cmd = mc_cmd->add_subcommand("merge", "Merge shard directories of one study into a new directory");
  merge_cmd->add_option("--out", merge.out, "Merged study directory (must not exist or be empty)")->required();
  merge_cmd->add_option("dirs", merge.dirs, "Shard directories")->required();
  addCommon(*merge_cmd, merge.quiet);

  cli::MonteCarloSummaryOptions summary;
  auto* summary_cmd = mc_cmd->add_subcommand("summary", "Print the paper-style table; write DIR/summary.csv, DIR/ompl/*.log, DIR/benchmark.db, DIR/figures/montecarlo.{png,svg}");
  summary_cmd->add_option("dir", summary.dir, "Study directory")->required();
  addCommon(*summary_cmd, summary.quiet);

  std::string worker_dir, worker_unit;
  auto* worker_cmd = mc_cmd->add_subcommand("worker", "");  // internal: one unit in this process
  worker_cmd->group("");
  worker_cmd->add_option("dir", worker_dir)->required();
  worker_cmd->add_option("unit", worker_unit)->required();

  cli::RiskCommandOptions risk;
  auto* risk_cmd = app.add_subcommand("risk", "Length against risk: plan at several range scales or engagement-probability bounds, keep the shortest verified path of each, write the Pareto front and its figure (resumable)");
  risk_cmd->add_option("--scenario", risk.scenario, "Scenario JSON file (default: the embedded default scenario)");
  risk_cmd->add_option("--scales", risk.scales, "Range scales S1,S2,... (each > 0; plan --range-scale)");
  risk_cmd->add_option("--max-risks", risk.max_risks, "Engagement probability bounds E1,E2,... in (0, 1) (plan --max-risk; needs zones with range_sigma)");
  risk_cmd->add_option("--planner", risk.planner, "Planner of every run (default " + planner::plannerKindName(planner::kDefaultPlannerKind) + ")");
  risk_cmd->add_option("--checker", risk.checker, geometry::checkerHelp());
  risk_cmd->add_option("--max-error", risk.max_error, "Mesh tolerance in LU for --checker mesh (default 1e-3)")->check(kDecimal);
  risk_cmd->add_option("--time", risk.time_s, "Budget per run in seconds (default 1)")->check(kDecimal);
  risk_cmd->add_option("--runs", risk.runs, "Runs per level, seeds SEED, SEED+1, ... (default 1)")->check(kNonEmpty);
  risk_cmd->add_option("--jobs", risk.jobs, "Runs at once (default 1)")->check(kNonEmpty);
  risk_cmd->add_option("--seed", risk.seed, "First seed (default 1)")->check(unsignedUpTo(std::numeric_limits<std::uint32_t>::max()));
  risk_cmd->add_option("-o,--out", risk.out, "Output directory (created if missing; rerun to resume)")->required();
  risk_cmd->add_flag("--no-figure", risk.no_figure, "Skip the figure (no matplotlib needed)");
  addCommon(*risk_cmd, risk.quiet);

  cli::FiguresOptions figs;
  auto* figs_cmd = app.add_subcommand("figures", "Draw the figures (PNG + SVG, matplotlib): plan view, lifted view, heading-plane slices, snapshots, turn rate; Monte Carlo plots");
  figs_cmd->add_option("--scenario", figs.scenario, "Scenario JSON file (default: the embedded default scenario)");
  figs_cmd->add_option("--path", figs.path, "Path JSON file written by ezlift plan: figures 1-5");
  figs_cmd->add_option("--montecarlo", figs.montecarlo, "Directory with trials.jsonl from ezlift montecarlo: the Monte Carlo plots");
  figs_cmd->add_option("--mesh", figs.mesh, "Zone meshes (.obj, from ezlift mesh) for the lifted view (default: meshed here)");
  figs_cmd->add_option("--mesh-max-error", figs.mesh_max_error, "Tolerance in LU of the meshes drawn in the lifted view (default 1e-2)");
  figs_cmd->add_option("-o,--out", figs.out, "Output directory (created if missing)")->required();
  figs_cmd->add_flag("--color-by-margin", figs.color_by_margin, "Colour the path by its local margin d/rho (plan and lifted views)");
  addCommon(*figs_cmd, figs.quiet);

  cli::SampleOptions sample;
  auto* sample_cmd = app.add_subcommand("sample", "Print a path's exact states at given times (CSV t,s,x,y,psi)");
  sample_cmd->add_option("--scenario", sample.scenario, "Scenario JSON file, for the speed (default: the embedded default scenario)");
  sample_cmd->add_option("--path", sample.path, "Path JSON file written by ezlift plan")->required();
  sample_cmd->add_option("--times", sample.times, "Times in TU (comma-separated)")->delimiter(',')->check(kNonEmpty);
  sample_cmd->add_option("--count", sample.count, "K evenly spaced times from start to end, both included");
  sample_cmd->add_option("-o,--output", sample.output, "Write the CSV here (default: stdout)");
  addCommon(*sample_cmd, sample.quiet);

  cli::ViewOptions view;
  auto* view_cmd = app.add_subcommand("view", "Write one self-contained HTML page: the lifted space in 3D, the plan view over time, the heading slices");
  view_cmd->add_option("--scenario", view.scenario, "Scenario JSON file (default: the embedded default scenario)");
  view_cmd->add_option("--path", view.paths, "Path JSON file written by ezlift plan (repeatable: shown together)");
  view_cmd->add_option("--mesh-max-error", view.mesh_max_error, "Tolerance in LU of the zone meshes in the page (default 1e-2)")->check(kNonEmpty);
  view_cmd->add_option("--title", view.title, "Page title (default: ezlift view: SCENARIO)");
  view_cmd->add_option("-o,--output", view.output, "Output page FILE.html")->required();
  addCommon(*view_cmd, view.quiet);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string msg = e.what();
    std::cerr << "ezlift: usage error: " << msg << " (see ezlift --help)\n";
    return cli::kExitBadInput;
  }

  // SIGTERM, SIGINT, SIGHUP: stop the children and remove the temporary files, then die of it.
  geometry::installTerminationCleanup();
  try {
    if (mesh_cmd->parsed()) return cli::runMesh(mesh);
    if (gen_cmd->parsed()) return cli::runGenerate(gen);
    if (plan_cmd->parsed()) return cli::runPlan(plan);
    if (verify_cmd->parsed()) return cli::runVerify(verify);
    if (cmp_cmd->parsed()) return cli::runCompare(cmp);
    if (merge_cmd->parsed()) return cli::runMonteCarloMerge(merge);
    if (summary_cmd->parsed()) return cli::runMonteCarloSummary(summary);
    if (worker_cmd->parsed()) return cli::runMonteCarloWorker(worker_dir, worker_unit);
    if (mc_cmd->parsed()) return cli::runMonteCarlo(mc);
    if (figs_cmd->parsed()) return cli::runFigures(figs);
    if (risk_cmd->parsed()) return cli::runRisk(risk);
    if (sample_cmd->parsed()) return cli::runSample(sample);
    if (view_cmd->parsed()) return cli::runView(view);
  } catch (const InputError& e) {
    std::cerr << "ezlift: " << e.what() << "\n";
    return cli::kExitBadInput;
  } catch (const meshes::MeshError& e) {
    std::cerr << "ezlift: " << e.what() << "\n";
    return cli::kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "ezlift: invalid argument: " << e.what() << "\n";
    return cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "ezlift: internal error: " << e.what() << "\n";
    return cli::kExitInternal;
  }
  return cli::kExitInternal;
}
