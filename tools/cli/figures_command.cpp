// `ezlift figures`, `ezlift sample` and the figure step of `ezlift plan --figure`: ezlift's
// figures are drawn by the Python/matplotlib tools in tools/figures (installed under
// share/ezlift/figures); this file validates the inputs with the library's strict parsers,
// prepares the files the script reads (scenario, path, zone meshes) in a private temporary
// directory, and runs the script without a shell.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "commands.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/geometry/termination_cleanup.h"
#include "ezlift/io/atomic_file.h"
#include "ezlift/io/text_file.h"
#include "ezlift/meshes/mesh_io.h"
#include "ezlift/meshes/zone_meshes.h"
#include "ezlift/planner/path_io.h"
#include "ezlift/study/child_process.h"

namespace ezlift::cli {

namespace fs = std::filesystem;

namespace {

bool isExecutable(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

/// The Python interpreter: $EZLIFT_PYTHON, else Debian's /usr/bin/python3 (where
/// python3-matplotlib installs; a python3 earlier on PATH, e.g. pyenv's, may lack it), else
/// python3 from PATH.
std::string pythonInterpreter() {
  if (const char* env = std::getenv("EZLIFT_PYTHON"); env && *env) return env;
  if (isExecutable("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

/// tools/figures/ezlift_figures.py: $EZLIFT_FIGURES_DIR, else beside the installed binary
/// (BIN/../share/ezlift/figures), else the source tree this binary was built from.
fs::path figureScript() {
  const char* name = "ezlift_figures.py";
  if (const char* env = std::getenv("EZLIFT_FIGURES_DIR"); env && *env) return fs::path(env) / name;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / EZLIFT_FIGURES_INSTALL_SUBDIR / name;
    if (fs::is_regular_file(installed, ec)) return installed;
  }
  return fs::path(EZLIFT_FIGURES_SOURCE_DIR) / name;
}

/// A private temporary directory, removed with everything in it when this goes out of scope.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "ezlift-figures-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) {
      throw InputError(fs::temp_directory_path().string(), "(file)",
                       std::string("cannot create a temporary directory: ") + std::strerror(errno));
    }
    path_ = tmpl;
    cleanup_ = std::make_unique<geometry::TerminationCleanupPath>(path_.string());  // removed on SIGTERM too
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
  std::unique_ptr<geometry::TerminationCleanupPath> cleanup_;
};

/// The scenario file to hand to the script: the user's file (or the embedded default) read
/// once and validated here, its validated copy written into `tmp`. The script never reads the
/// user's file itself: an input may be a pipe (`<(cat s.json)`), readable only once.
std::string scenarioFile(const std::optional<std::string>& scenario, const TempDir& tmp,
                         geometry::Scenario& loaded) {
  loaded = scenario ? geometry::loadScenario(*scenario) : geometry::defaultScenario();
  const std::string file = (tmp.path() / "scenario.json").string();
  geometry::saveScenario(loaded, file);
  return file;
}

/// The figures sample the path every 0.004 LU at the finest (tools/figures/ezlift_figures:
/// snapshots, plan view): bounded by kMaxPathSamples, as `sample --count` is.
constexpr double kFigureSampleStep = 0.004;

void requireDrawablePath(const geometry::ControlPath& path, const std::string& source) {
  const std::size_t n = path.sampleCount(kFigureSampleStep);
  if (n > geometry::kMaxPathSamples) {
    std::ostringstream msg;
    msg << "the path is " << path.length() << " LU long in " << path.segments.size()
        << " segments: drawing it takes " << (n == SIZE_MAX ? std::string("too many") : std::to_string(n))
        << " states at " << kFigureSampleStep << " LU, more than " << geometry::kMaxPathSamples;
    throw InputError(source, "segments", msg.str());
  }
}

/// The path drawn must belong to the scenario drawn: it starts at the scenario's start and
/// states the scenario's goal (when it states one), within the verifier's tolerances. (The path
/// need not be valid: figures of a failing path are how one looks at it.)
void requirePathOfScenario(const planner::PathRecord& record, const geometry::Scenario& scenario,
                           const std::string& source, const std::string& scenario_source) {
  const geometry::VerificationOptions tol;
  const geometry::LiftedState& a = record.path.start;
  const geometry::LiftedState& b = scenario.start;
  if (!(std::hypot(a.x - b.x, a.y - b.y) <= tol.position_tolerance) ||
      !(std::abs(geometry::angleDifference(a.psi, b.psi)) <= tol.heading_tolerance)) {
    std::ostringstream msg;
    msg << "the path starts at (" << a.x << ", " << a.y << ", " << a.psi << "), not at the start of " << scenario_source
        << " (" << b.x << ", " << b.y << ", " << b.psi << "): a path of another scenario?";
    throw InputError(source, "start", msg.str());
  }
  if (record.goal_stated) {
    const geometry::Goal& g = scenario.goal;
    const bool heading_ok = record.goal.heading.has_value() == g.heading.has_value() &&
                            (!g.heading || std::abs(geometry::angleDifference(*record.goal.heading, *g.heading)) <=
                                               tol.heading_tolerance);
    if (!((record.goal.position - g.position).norm() <= tol.position_tolerance) || !heading_ok) {
      throw InputError(source, "goal", "not the goal of " + scenario_source + ": a path of another scenario?");
    }
  }
}

/// `figures --mesh FILE` must hold the meshes of this scenario's zones: one closed mesh
/// `ez_<i>` per zone i (as `ezlift mesh` writes them), each about its zone's centre (in its
/// planar bounding box), and no other `ez_` mesh. Other meshes (`obstacle_...`) are drawn too.
/// `copy` is the validated copy in the private directory (the user's file is read once).
void requireMeshesOfScenario(const std::string& copy, const std::string& source, const geometry::Scenario& scenario,
                             const std::string& scenario_source) {
  std::vector<meshes::NamedMesh> loaded;
  try {
    loaded = meshes::importMeshes(copy);
  } catch (const InputError& e) {
    throw InputError(source, "--mesh", e.reason());
  } catch (const meshes::MeshError& e) {
    std::string what = e.what();
    if (what.rfind(copy, 0) == 0) what = what.substr(copy.size() + (what.size() > copy.size() + 1 ? 2 : 0));
    throw InputError(source, "--mesh", what);
  }
  // Zone i's mesh is ez_<i>; other meshes (obstacles) are drawn as they are.
  const std::vector<const meshes::NamedMesh*> of_zone =
      meshes::zoneMeshesByIndex(loaded, scenario.zones.size(), source, "--mesh", meshes::OtherMeshNames::kIgnore);
  for (std::size_t i = 0; i < of_zone.size(); ++i) {
    const meshes::NamedMesh& m = *of_zone[i];
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (const auto& v : m.mesh.vertices) {
      x0 = std::min(x0, v.x());
      x1 = std::max(x1, v.x());
      y0 = std::min(y0, v.y());
      y1 = std::max(y1, v.y());
    }
    const auto c = scenario.zones[i].center();
    if (!(c.x() >= x0 && c.x() <= x1 && c.y() >= y0 && c.y() <= y1)) {
      throw InputError(source, "--mesh", "mesh '" + m.name + "' is not about zone " + std::to_string(i) +
                                             "'s centre of " + scenario_source + ": the meshes of another scenario?");
    }
  }
}

/// `figures --out DIR`: an existing writable directory, or a new one in an existing writable
/// directory (the script creates it). Checked before any work.
void checkOutputDirectory(const std::string& out) {
  struct stat st {};
  if (out.empty()) throw InputError(out, "--out", "empty directory name");
  if (::stat(out.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode)) throw InputError(out, "--out", "exists and is not a directory");
    if (::access(out.c_str(), W_OK | X_OK) != 0) throw InputError(out, "--out", "directory is not writable");
    return;
  }
  fs::path parent = fs::path(out).lexically_normal();
  if (!parent.has_filename()) parent = parent.parent_path();  // "a/b/" -> "a/b"
  parent = parent.parent_path();
  const std::string dir = parent.empty() ? std::string(".") : parent.string();
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    throw InputError(out, "--out", "cannot create directory: '" + dir + "' does not exist");
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0) throw InputError(out, "--out", "cannot create directory: '" + dir + "' is not writable");
}

}  // namespace

int runFigureScript(const std::vector<std::string>& args) {
  const fs::path script = figureScript();
  std::error_code ec;
  if (!fs::is_regular_file(script, ec)) {
    std::cerr << "ezlift: figures: the figure tools are not installed (" << script.string()
              << " is missing; set EZLIFT_FIGURES_DIR to the directory of ezlift_figures.py)\n";
    return kExitMissingDependency;
  }
  std::vector<std::string> argv_s{pythonInterpreter(), "-B", script.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  // A child that dies with ezlift (PR_SET_PDEATHSIG) and is terminated, with the temporary
  // files removed, when ezlift gets SIGTERM/SIGINT/SIGHUP (study/child_process.h); the script
  // writes to ezlift's own stdout and stderr.
  study::ChildProcessOptions launch;
  launch.search_path = true;  // "python3" from PATH
  launch.capture_output = false;
  study::ChildResult result;
  try {
    result = study::runChildProcess(argv_s, launch);
  } catch (const std::exception& e) {  // fork or waitpid failed
    std::cerr << "ezlift: internal error: cannot run " << argv_s[0] << ": " << e.what() << "\n";
    return kExitInternal;
  }
  if (result.exit_code == 127) {
    std::cerr << "ezlift: figures: cannot run " << argv_s[0]
              << ": install the Debian packages python3 and python3-matplotlib (tools/setup.sh)\n";
    return kExitMissingDependency;
  }
  if (result.signal != 0) {
    std::cerr << "ezlift: internal error: the figure tools were killed by signal " << result.signal << "\n";
    return kExitInternal;
  }
  const int code = result.exit_code;
  if (code == kExitOk || code == kExitBadInput || code == kExitMissingDependency) return code;
  if (code > 128) {  // the script's exit on SIGTERM/SIGHUP (sent by someone else than ezlift)
    std::cerr << "ezlift: internal error: the figure tools were stopped by signal " << code - 128 << "\n";
  }
  return kExitInternal;  // the script printed its one-line internal error
}

int runFigures(const FiguresOptions& o) {
  if (!o.path && !o.montecarlo) {
    throw InputError("<argument>", "--path", "give --path PATH.json (figures 1-5) and/or --montecarlo DIR");
  }
  if (!std::isfinite(o.mesh_max_error) || o.mesh_max_error <= 0.0) {
    throw InputError("<argument>", "--mesh-max-error", "must be a finite number > 0");
  }
  checkOutputDirectory(o.out);  // before any work
  struct stat mesh_st {};
  const bool mesh_regular = o.mesh && ::stat(o.mesh->c_str(), &mesh_st) == 0 && S_ISREG(mesh_st.st_mode);
  // A pipe (`--mesh <(cat Z.obj)`) has no extension to check: its copy is read as OBJ.
  std::string mesh_ext = o.mesh ? fs::path(*o.mesh).extension().string() : std::string();
  for (char& c : mesh_ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (mesh_regular && mesh_ext != ".obj") {
    throw InputError(*o.mesh, "--mesh", "the lifted view reads .obj meshes (write them with ezlift mesh --output X.obj)");
  }
  TempDir tmp;
  std::vector<std::string> written;
  if (o.path) {
    // Every input is read once, here; the script reads the validated copies in `tmp`.
    geometry::Scenario scenario;
    const std::string scenario_file = scenarioFile(o.scenario, tmp, scenario);
    const planner::PathRecord record = planner::loadPathRecord(*o.path);
    if (record.status != "solved") {
      throw InputError(*o.path, "status", "the path file holds no path (status \"" + record.status + "\")");
    }
    requireDrawablePath(record.path, *o.path);
    requirePathOfScenario(record, scenario, *o.path, o.scenario.value_or("<default>"));
    const std::string path_file = (tmp.path() / "path.json").string();
    planner::savePathRecord(record, path_file);
    std::vector<std::string> args{"all", "--scenario", scenario_file, "--path", path_file, "--out", o.out};
    if (o.color_by_margin) args.push_back("--color-by-margin");
    if (o.mesh) {
      const std::string mesh_file = (tmp.path() / "given_zones.obj").string();
      io::writeFileAtomically(mesh_file, io::readTextFile(*o.mesh, std::size_t{1} << 30));
      requireMeshesOfScenario(mesh_file, *o.mesh, scenario, o.scenario.value_or("<default>"));
      args.insert(args.end(), {"--mesh", mesh_file});
    } else if (!scenario.zones.empty()) {
      // Bounded work: the triangle budget of every mesh command, and the mesher's own limits.
      std::vector<meshes::NamedMesh> zone_meshes;
      try {
        meshes::requireMeshableZones(scenario.zones, {o.mesh_max_error}, o.scenario.value_or("<default>"));
        zone_meshes = meshes::meshZones(scenario.zones, {o.mesh_max_error});
      } catch (const std::invalid_argument& e) {
        throw InputError("<argument>", "--mesh-max-error", e.what());
      }
      const std::string mesh_file = (tmp.path() / "zones.obj").string();
      meshes::exportMeshes(mesh_file, zone_meshes);
      args.insert(args.end(), {"--mesh", mesh_file});
    }
    const int code = runFigureScript(args);
    if (code != kExitOk) return code;
    for (const char* n : {"plan_view", "lifted_view", "heading_slices", "snapshots", "turn_rate"}) written.push_back(n);
  }
  if (o.montecarlo) {
    const int code = runFigureScript({"montecarlo", "--trials", *o.montecarlo, "--out", o.out});
    if (code != kExitOk) return code;
    written.push_back("montecarlo");
  }
  if (!o.quiet) {
    std::cerr << "ezlift figures: wrote";
    for (const auto& w : written) std::cerr << " " << w;
    std::cerr << " (.png and .svg" << (o.path ? ", and snapshots.json" : "") << ") -> " << o.out << "\n";
  }
  return kExitOk;
}

int drawPlanFigure(const std::string& figure, const geometry::Scenario& scenario,
                   const planner::PathRecord& record) {
  TempDir tmp;
  const std::string scenario_file = (tmp.path() / "scenario.json").string();
  const std::string path_file = (tmp.path() / "path.json").string();
  geometry::saveScenario(scenario, scenario_file);
  planner::savePathRecord(record, path_file);
  return runFigureScript({"plan", "--scenario", scenario_file, "--path", path_file, "--output", figure});
}

std::vector<std::string> checkFigureOutput(const std::string& figure) {
  const fs::path p(figure);
  const std::string ext = p.extension().string();
  if (ext != ".png" && ext != ".svg") {
    throw InputError(figure, "--figure", "must end in .png or .svg (both are written)");
  }
  std::vector<std::string> files;
  for (const char* e : {".png", ".svg"}) {
    const std::string f = fs::path(p).replace_extension(e).string();
    (void)io::checkOutputFile(f, "--figure");
    files.push_back(f);
  }
  return files;
}

int runSample(const SampleOptions& o) {
  if (o.output) (void)io::checkOutputFile(*o.output, "--output");  // before any work
  const geometry::Scenario scenario = o.scenario ? geometry::loadScenario(*o.scenario) : geometry::defaultScenario();
  const planner::PathRecord record = planner::loadPathRecord(o.path);
  if (record.status != "solved") {
    throw InputError(o.path, "status", "the path file holds no path (status \"" + record.status + "\")");
  }
  const double v = scenario.vehicle.speed;
  const double total_t = record.path.length() / v;
  std::vector<double> times = o.times;
  if (o.count) {
    if (*o.count < 1 || static_cast<std::size_t>(*o.count) > geometry::kMaxPathSamples) {
      throw InputError("<argument>", "--count", "must be in [1, " + std::to_string(geometry::kMaxPathSamples) + "]");
    }
    for (int k = 0; k < *o.count; ++k) times.push_back(*o.count == 1 ? 0.0 : total_t * k / (*o.count - 1));
  }
  if (times.empty()) throw InputError("<argument>", "--times", "give --times T1,T2,... or --count K");
  if (times.size() > geometry::kMaxPathSamples) {
    throw InputError("<argument>", "--times", "at most " + std::to_string(geometry::kMaxPathSamples) + " times");
  }
  for (double t : times) {
    if (!std::isfinite(t) || t < 0.0 || t > total_t * (1.0 + 1e-12) + 1e-12) {
      throw InputError("<argument>", "--times", "every time must lie in [0, " + std::to_string(total_t) + "] TU");
    }
  }
  std::ostringstream out;
  out << std::setprecision(17) << "t,s,x,y,psi\n";
  std::vector<double> arcs;
  arcs.reserve(times.size());
  for (double t : times) arcs.push_back(t * v);
  const std::vector<geometry::LiftedState> states = record.path.statesAt(arcs);  // one pass, not a search per time
  for (std::size_t k = 0; k < times.size(); ++k) {
    const geometry::LiftedState& q = states[k];
    out << times[k] << "," << arcs[k] << "," << q.x << "," << q.y << "," << q.psi << "\n";
  }
  if (o.output) {
    io::writeFileAtomically(*o.output, out.str());
  } else {
    std::cout << out.str();
  }
  return kExitOk;
}

}  // namespace ezlift::cli
