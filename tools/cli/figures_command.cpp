// `ezlift figures`, `ezlift sample` and the figure step of `ezlift plan --figure`: ezlift's
// figures are drawn by the Python/matplotlib tools in tools/figures (installed under
// share/ezlift/figures); this file validates the inputs with the library's strict parsers,
// prepares the files the script reads (scenario, path, zone meshes) in a private temporary
// directory, and runs the script without a shell.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "commands.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/geometry/input_error.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/geometry/text_file.h"
#include "ezlift/meshes/mesh_io.h"
#include "ezlift/meshes/zone_meshes.h"
#include "ezlift/planner/path_io.h"

extern char** environ;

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
};

/// The scenario file to hand to the script: the user's file (validated), or the embedded
/// default written into `tmp`.
std::string scenarioFile(const std::optional<std::string>& scenario, const TempDir& tmp,
                         geometry::Scenario& loaded) {
  if (scenario) {
    loaded = geometry::loadScenario(*scenario);
    return *scenario;
  }
  loaded = geometry::defaultScenario();
  const std::string file = (tmp.path() / "scenario.json").string();
  geometry::saveScenario(loaded, file);
  return file;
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
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (rc != 0) {
    std::cerr << "ezlift: figures: cannot run " << argv_s[0] << " (" << std::strerror(rc)
              << "): install the Debian packages python3 and python3-matplotlib (tools/setup.sh)\n";
    return kExitMissingDependency;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      std::cerr << "ezlift: internal error: waiting for the figure tools: " << std::strerror(errno) << "\n";
      return kExitInternal;
    }
  }
  if (!WIFEXITED(status)) {
    std::cerr << "ezlift: internal error: the figure tools were killed by signal " << WTERMSIG(status) << "\n";
    return kExitInternal;
  }
  const int code = WEXITSTATUS(status);
  if (code == kExitOk || code == kExitBadInput || code == kExitMissingDependency) return code;
  return kExitInternal;  // the script printed its one-line internal error
}

int runFigures(const FiguresOptions& o) {
  if (!o.path && !o.montecarlo) {
    throw InputError("<argument>", "--path", "give --path PATH.json (figures 1-5) and/or --montecarlo DIR");
  }
  if (!std::isfinite(o.mesh_max_error) || o.mesh_max_error <= 0.0) {
    throw InputError("<argument>", "--mesh-max-error", "must be a finite number > 0");
  }
  TempDir tmp;
  std::vector<std::string> written;
  if (o.path) {
    geometry::Scenario scenario;
    const std::string scenario_file = scenarioFile(o.scenario, tmp, scenario);
    const planner::PathRecord record = planner::loadPathRecord(*o.path);
    if (record.status != "solved") {
      throw InputError(*o.path, "status", "the path file holds no path (status \"" + record.status + "\")");
    }
    std::vector<std::string> args{"all", "--scenario", scenario_file, "--path", *o.path, "--out", o.out};
    if (o.mesh) {
      if (meshes::meshFormatForPath(*o.mesh) != meshes::MeshFormat::Obj) {
        throw InputError(*o.mesh, "--mesh", "the lifted view reads .obj meshes (write them with ezlift mesh --output X.obj)");
      }
      (void)geometry::readTextFile(*o.mesh, std::size_t{1} << 30);  // exists, readable, non-empty
      args.insert(args.end(), {"--mesh", *o.mesh});
    } else if (!scenario.zones.empty()) {
      const std::string mesh_file = (tmp.path() / "zones.obj").string();
      meshes::exportMeshes(mesh_file, meshes::meshZones(scenario.zones, {o.mesh_max_error}));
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

void checkFigureOutput(const std::string& figure) {
  const fs::path p(figure);
  const std::string ext = p.extension().string();
  if (ext != ".png" && ext != ".svg") {
    throw InputError(figure, "--figure", "must end in .png or .svg (both are written)");
  }
  std::error_code ec;
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) throw InputError(figure, "--figure", "directory does not exist");
  if (::access(dir.c_str(), W_OK) != 0) throw InputError(figure, "--figure", "directory is not writable");
}

int runSample(const SampleOptions& o) {
  const geometry::Scenario scenario = o.scenario ? geometry::loadScenario(*o.scenario) : geometry::defaultScenario();
  const planner::PathRecord record = planner::loadPathRecord(o.path);
  if (record.status != "solved") {
    throw InputError(o.path, "status", "the path file holds no path (status \"" + record.status + "\")");
  }
  const double v = scenario.vehicle.speed;
  const double total_t = record.path.length() / v;
  std::vector<double> times = o.times;
  if (o.count) {
    if (*o.count < 1 || *o.count > 1000000) throw InputError("<argument>", "--count", "must be in [1, 1000000]");
    for (int k = 0; k < *o.count; ++k) times.push_back(*o.count == 1 ? 0.0 : total_t * k / (*o.count - 1));
  }
  if (times.empty()) throw InputError("<argument>", "--times", "give --times T1,T2,... or --count K");
  for (double t : times) {
    if (!std::isfinite(t) || t < 0.0 || t > total_t * (1.0 + 1e-12) + 1e-12) {
      throw InputError("<argument>", "--times", "every time must lie in [0, " + std::to_string(total_t) + "] TU");
    }
  }
  std::ostringstream out;
  out << std::setprecision(17) << "t,s,x,y,psi\n";
  for (double t : times) {
    const double s = t * v;
    const geometry::LiftedState q = record.path.stateAt(s);
    out << t << "," << s << "," << q.x << "," << q.y << "," << q.psi << "\n";
  }
  if (o.output) {
    geometry::writeTextFileAtomically(*o.output, out.str());
  } else {
    std::cout << out.str();
  }
  return kExitOk;
}

}  // namespace ezlift::cli
