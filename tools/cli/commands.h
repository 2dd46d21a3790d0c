#pragma once
/// \file commands.h
/// The `ezlift` subcommands: option structs filled by the argument parser (main.cpp, the only
/// translation unit that sees CLI11) and run functions that call the library. Each run function
/// returns the process exit code; errors travel as exceptions and are mapped in main.cpp.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "exit_code.h"
#include "ezlift/geometry/checker_kind.h"
#include "ezlift/planner/planner_kind.h"

namespace ezlift::geometry {
struct Scenario;
}
namespace ezlift::planner {
struct PathRecord;
}

namespace ezlift::cli {

struct MeshOptions {
  std::optional<std::string> scenario;  ///< none: the embedded default scenario
  std::string output;                   ///< .obj .stl .ply .gltf .glb
  double max_error = 1e-3;              ///< LU
  std::vector<std::string> obstacles;   ///< extra closed meshes to import
  bool quiet = false;
};
int runMesh(const MeshOptions& options);

struct GenerateOptions {
  int zones = 16;
  std::uint64_t seed = 1;
  std::string model = "cardioid";             ///< cardioid | bez
  std::optional<double> pursuer_range;        ///< bez: R (LU), default 0.1
  std::optional<double> speed_ratio;          ///< bez: μ, default 0.5
  std::optional<double> capture_radius;       ///< bez: r (LU), default 0
  std::optional<std::string> output;  ///< none: stdout
  bool quiet = false;
};
int runGenerate(const GenerateOptions& options);

struct PlanCommandOptions {
  std::optional<std::string> scenario;  ///< none: the embedded default scenario
  std::string planner = planner::plannerKindName(planner::kDefaultPlannerKind);
  std::string checker = geometry::checkerKindName(geometry::kDefaultCheckerKind);  ///< analytic | mesh
  double time_s = 1.0;
  std::optional<std::uint64_t> iterations;
  std::uint32_t seed = 1;
  unsigned int threads = 0;             ///< PlanOptions::threads (0, the default: all hardware threads)
  std::vector<std::string> params;      ///< "name=value"
  double max_error = 1e-3;              ///< mesh checker tolerance (LU)
  std::optional<std::string> output;    ///< path JSON
  std::optional<std::string> mesh_output;  ///< also export the zone meshes and the path
  bool baseline = false;                ///< OMPL's discrete motion validator (the paper's set-up)
  std::optional<std::string> figure;    ///< also draw the plan view: FILE.png and FILE.svg
  std::optional<std::string> view;      ///< also write the interactive page FILE.html (ezlift view)
  double range_scale = 1.0;             ///< plan with every zone range scaled by this
  std::optional<double> max_risk;       ///< plan for an engagement probability <= this
  bool quiet = false;
};
int runPlan(const PlanCommandOptions& options);

struct VerifyOptions {
  std::optional<std::string> scenario;
  std::string path;
  bool quiet = false;
};
int runVerify(const VerifyOptions& options);

struct CompareCommandOptions {
  std::optional<std::string> scenario;  ///< none: the embedded default scenario
  std::size_t states = 10000;
  std::size_t motions = 10000;
  std::uint64_t seed = 1;               ///< sampling seed; with --plan also the first planning seed
  std::string max_error = "1e-3";       ///< comma-separated list (LU)
  double max_length = 0.3;              ///< LU, longest sampled motion piece
  double seam_fraction = 0.125;
  std::optional<std::string> meshes;    ///< zone meshes to compare instead of ezlift's
  std::optional<std::string> output;    ///< report JSON
  bool plan = false;
  std::string planner = "rrtstar";
  double time_s = 1.0;
  std::optional<std::uint64_t> iterations;
  int runs = 3;
  bool quiet = false;
};
int runCompare(const CompareCommandOptions& options);
struct MonteCarloOptions {
  std::string zones;                 ///< "4,8,16"
  int scenarios = 50;
  std::string budgets;               ///< "0.1,0.5,1" as written (the keys of the results)
  std::string planners = "rrtstar";  ///< "rrtstar,rrtstar+discrete,..."
  std::string checkers = "analytic"; ///< "analytic,mesh"
  std::uint64_t seed = 1;
  std::optional<std::string> filter_budget;  ///< default 10 (s) or 5000 (iterations)
  std::string filter_planner = "connect-rrtstar";
  std::string feasibility = "any-solved";  ///< or "reference"
  std::string threads = "1";         ///< thread counts per trial, "1,2" (0: all hardware threads)
  bool iterations = false;           ///< budgets count iterations instead of seconds
  double max_error = 1e-3;
  std::string model = "cardioid";             ///< cardioid | bez
  std::optional<double> pursuer_range;        ///< bez: R (LU), default 0.1
  std::optional<double> speed_ratio;          ///< bez: μ, default 0.5
  std::optional<double> capture_radius;       ///< bez: r (LU), default 0
  std::string out;
  int jobs = 1;
  std::string shard = "0/1";
  bool dry_run = false;              ///< validate and report the study's size; run and write nothing
  bool reference_runs_only = false;  ///< StudyOptions::reference_runs_only
  bool quiet = false;
};
int runMonteCarlo(const MonteCarloOptions& options);

struct MonteCarloMergeOptions {
  std::string out;
  std::vector<std::string> dirs;
  bool quiet = false;
};
int runMonteCarloMerge(const MonteCarloMergeOptions& options);

struct MonteCarloSummaryOptions {
  std::string dir;
  bool quiet = false;
};
int runMonteCarloSummary(const MonteCarloSummaryOptions& options);

/// The hidden worker: runs one unit of DIR's study in this process and prints its JSON line.
int runMonteCarloWorker(const std::string& dir, const std::string& unit);

struct RiskCommandOptions {
  std::optional<std::string> scenario;  ///< none: the embedded default scenario
  std::optional<std::string> scales;     ///< "S1,S2,..."
  std::optional<std::string> max_risks;  ///< "E1,E2,..."
  std::string planner = planner::plannerKindName(planner::kDefaultPlannerKind);
  std::string checker = geometry::checkerKindName(geometry::kDefaultCheckerKind);
  double max_error = 1e-3;
  double time_s = 1.0;
  int runs = 1;
  int jobs = 1;
  std::uint32_t seed = 1;
  std::string out;
  bool no_figure = false;
  bool quiet = false;
};
/// 0 when some level is solved, 3 when none is.
int runRisk(const RiskCommandOptions& options);

struct FiguresOptions {
  std::optional<std::string> scenario;    ///< none: the embedded default scenario
  std::optional<std::string> path;        ///< path JSON: figures 1-5
  std::optional<std::string> montecarlo;  ///< directory holding trials.jsonl: the Monte Carlo plots
  std::optional<std::string> mesh;        ///< zone meshes (.obj) for the lifted view; none: meshed here
  double mesh_max_error = 1e-2;           ///< LU, tolerance of the meshes drawn in the lifted view
  std::string out;                        ///< output directory (created if missing)
  bool color_by_margin = false;  ///< colour the path by its local margin
  bool quiet = false;
};
int runFigures(const FiguresOptions& options);

struct SampleOptions {
  std::optional<std::string> scenario;  ///< for the speed; none: the embedded default scenario
  std::string path;
  std::vector<double> times;            ///< TU
  std::optional<int> count;             ///< evenly spaced times over the flight, both ends included
  std::optional<std::string> output;    ///< CSV; none: stdout
  bool quiet = false;
};
int runSample(const SampleOptions& options);

/// Runs tools/figures/ezlift_figures.py with `args` (no shell). Returns 0, kExitBadInput or
/// kExitMissingDependency (the script has printed its one-line message), else kExitInternal.
int runFigureScript(const std::vector<std::string>& args);
/// Draws the plan view of `scenario` and `record` (its path when solved) as FILE.png + FILE.svg.
int drawPlanFigure(const std::string& figure, const geometry::Scenario& scenario,
                   const planner::PathRecord& record);
/// Throws InputError(figure, "--figure", ...) unless `figure` ends in .png/.svg and both
/// FILE.png and FILE.svg can be written (io::checkOutputFile). Returns the two files.
std::vector<std::string> checkFigureOutput(const std::string& figure);

/// An output file and the option that names it.
struct NamedOutput {
  std::string field;  ///< e.g. "--mesh-output"
  std::string path;
};
/// Throws InputError(path, field, ...) when two outputs resolve to the same file (a character
/// device such as /dev/null excepted).
void requireDistinctOutputs(const std::vector<NamedOutput>& outputs);
/// Throws InputError(path, field, ...) when an output is an existing input file (same inode):
/// `plan --scenario s.json --output s.json` replaced the scenario.
void requireOutputsAreNotInputs(const std::vector<NamedOutput>& outputs, const std::vector<NamedOutput>& inputs);

struct ViewOptions {
  std::optional<std::string> scenario;  ///< none: the embedded default scenario
  std::vector<std::string> paths;       ///< path JSON files, shown together
  double mesh_max_error = 1e-2;         ///< LU, tolerance of the zone meshes in the page
  std::optional<std::string> title;     ///< none: "ezlift view: SCENARIO"
  std::string output;                   ///< FILE.html
  bool quiet = false;
};
int runView(const ViewOptions& options);

/// A path record (not owned) and the name the page's legend gives it.
struct NamedPathRecord {
  std::string name;
  const planner::PathRecord* record = nullptr;
};
/// Writes the interactive page (tools/viewer, three.js inlined) of `scenario` and `paths`
/// (solved, planned for it) to `output`. Returns 0, or kExitMissingDependency when the viewer's
/// files or three.js are missing (one line printed); throws InputError for bad input.
int writeViewPage(const std::string& output, const geometry::Scenario& scenario, const std::string& source,
                  const std::vector<NamedPathRecord>& paths, double mesh_max_error, const std::string& title);
/// Throws InputError unless writeViewPage can show `scenario` at `mesh_max_error` (a valid
/// tolerance, and not more zone triangles than a page holds).
void checkViewScenario(const geometry::Scenario& scenario, const std::string& source, double mesh_max_error);
/// Throws InputError(output, option, ...) unless `output` ends in .html (or is a device or FIFO)
/// and its directory exists and is writable.
void checkViewOutput(const std::string& output, const std::string& option);
/// Standard base64 of `bytes`.
std::string base64(const std::string& bytes);

}  // namespace ezlift::cli
