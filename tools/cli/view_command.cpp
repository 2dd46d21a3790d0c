// `ezlift view` and the page step of `ezlift plan --view`: one self-contained HTML page of the
// lifted space, the plan view over time and the heading slices. The page's code is
// tools/viewer/ (viewer.html, ezlift_viewer.js; installed under share/ezlift/viewer); three.js is
// the pinned npm package that tools/setup.sh unpacks into third_party/three/. This file checks
// the inputs with the library's strict parsers, computes what the page shows with the library
// (zone meshes, sampled range tables, the paths' exact states and their closest zones) and fills
// the template: three.js as data: URLs in an import map, the scene as JSON with little-endian
// base64 arrays, the viewer module inline. The page needs no network and no server.
#include <unistd.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/bez_range.h"
#include "ezlift/geometry/cardioid_range.h"
#include "ezlift/geometry/path_risk.h"
#include "ezlift/geometry/table_range.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/motion_piece.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/io/atomic_file.h"
#include "ezlift/io/text_file.h"
#include "ezlift/meshes/zone_meshes.h"
#include "ezlift/planner/path_io.h"

namespace ezlift::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kThreeVersion = "0.169.0";  // tools/setup.sh pins the same
/// Samples of each zone's range table ρ(α), α ∈ [0, 2π).
constexpr int kRangeSamples = 360;
/// Zone triangles a page may hold (~40 bytes each in the page: ~80 MB): beyond, browsers choke.
constexpr std::size_t kMaxViewTriangles = 2000000;
/// Most samples per path (a path is sampled every R/25 of arc, at least 200 times).
constexpr std::size_t kMaxPathSamples = 20000;

/// The directory named by $ENV, else BIN/../share/ezlift/viewer[/SUB] if it holds `probe`, else `fallback`.
fs::path findDir(const char* env, const char* sub, const char* probe, const fs::path& fallback) {
  if (const char* e = std::getenv(env); e && *e) return e;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    fs::path installed = exe.parent_path().parent_path() / EZLIFT_VIEWER_INSTALL_SUBDIR;
    if (*sub) installed /= sub;
    if (fs::is_regular_file(installed / probe, ec)) return installed;
  }
  return fallback;
}

fs::path viewerDir() {
  return findDir("EZLIFT_VIEWER_DIR", "", "viewer.html", EZLIFT_VIEWER_SOURCE_DIR);
}
fs::path threeDir() {
  return findDir("EZLIFT_THREE_DIR", "three", "three.module.min.js", EZLIFT_THREE_SOURCE_DIR);
}

/// Little-endian bytes of each value, base64.
template <typename T>
std::string base64Array(const std::vector<T>& values) {
  static_assert(sizeof(T) == 4, "4-byte values");
  std::string bytes;
  bytes.reserve(values.size() * 4);
  for (T v : values) {
    std::uint32_t u = 0;
    std::memcpy(&u, &v, 4);
    for (int b = 0; b < 4; ++b) bytes.push_back(static_cast<char>((u >> (8 * b)) & 0xffu));
  }
  return base64(bytes);
}

/// The page's frame: positions are stored as float32 in units of the domain's larger side,
/// from its lower-left corner, so that any domain the library accepts (1e-6 to 1e300 LU wide,
/// anywhere) keeps float32's relative precision and the GPU sees numbers of order 1.
struct PageFrame {
  double x0 = 0.0, y0 = 0.0, scale = 1.0;
  explicit PageFrame(const geometry::Domain& d)
      : x0(d.x_min), y0(d.y_min), scale(std::max(d.width(), d.height())) {}
  double x(double world) const { return (world - x0) / scale; }
  double y(double world) const { return (world - y0) / scale; }
  double length(double world) const { return world / scale; }
};

/// A float32 value (clamped: a double beyond float's range would be undefined behaviour).
float toFloat(double v) {
  constexpr double kMax = std::numeric_limits<float>::max();
  return static_cast<float>(std::isnan(v) ? v : std::clamp(v, -kMax, kMax));
}

std::string htmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

/// JSON text safe inside a <script> element: no '<' at all ('<' occurs in JSON only inside
/// strings, where "\u003c" reads back the same). Escaping "</" alone was not enough: "<!--"
/// followed by "<script" (a title, a file name or a path file's planner field) switches the
/// HTML parser into the script's double-escaped state, and the page's script never ran.
std::string scriptSafeJson(const nlohmann::json& j) {
  const std::string text = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

/// The template with every slot @NAME@ replaced by values[NAME], in one pass (a value is never
/// scanned for slots). Every slot of `values` must occur at least once.
std::string fillTemplate(const std::string& tmpl, const std::map<std::string, std::string>& values) {
  std::string out;
  std::map<std::string, int> used;
  std::size_t pos = 0;
  while (pos < tmpl.size()) {
    const std::size_t at = tmpl.find('@', pos);
    if (at == std::string::npos) break;
    const std::size_t end = tmpl.find('@', at + 1);
    if (end == std::string::npos) break;
    const auto it = values.find(tmpl.substr(at + 1, end - at - 1));
    if (it == values.end()) {  // a lone '@': keep it, look again from the next character
      out.append(tmpl, pos, at + 1 - pos);
      pos = at + 1;
      continue;
    }
    out.append(tmpl, pos, at - pos);
    out += it->second;
    ++used[it->first];
    pos = end + 1;
  }
  out.append(tmpl, std::min(pos, tmpl.size()), std::string::npos);
  for (const auto& [name, value] : values) {
    if (used[name] == 0) throw std::runtime_error("viewer.html has no slot @" + name + "@");
  }
  return out;
}

/// The model's parameters, for the page's tooltips.
nlohmann::json modelParams(const geometry::RangeModel& range) {
  if (const auto* c = dynamic_cast<const geometry::CardioidRange*>(&range)) {
    return {{"r_max", c->rMax()}, {"r_min", c->minRange()}};
  }
  if (const auto* b = dynamic_cast<const geometry::BezRange*>(&range)) {
    return {{"pursuer_range", b->pursuerRange()}, {"speed_ratio", b->speedRatio()},
            {"capture_radius", b->captureRadius()}};
  }
  if (const auto* t = dynamic_cast<const geometry::TableRange*>(&range)) {
    return {{"samples", t->ranges().size()}, {"max_range", range.maxRange()}, {"min_range", range.minRange()}};
  }
  return {{"max_range", range.maxRange()}, {"min_range", range.minRange()}};
}

nlohmann::json zonesJson(const geometry::Scenario& scenario, const PageFrame& frame, double max_error) {
  const std::vector<meshes::NamedMesh> meshed = meshes::meshZones(scenario.zones, {max_error});
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < scenario.zones.size(); ++i) {
    const geometry::EngagementZone& z = scenario.zones[i];
    std::vector<float> rho(kRangeSamples);
    for (int k = 0; k < kRangeSamples; ++k) {
      rho[static_cast<std::size_t>(k)] = toFloat(frame.length(z.range().range(geometry::kTwoPi * k / kRangeSamples)));
    }
    std::vector<float> positions;
    positions.reserve(meshed[i].mesh.vertices.size() * 3);
    for (const auto& v : meshed[i].mesh.vertices) {
      positions.push_back(toFloat(frame.x(v.x())));
      positions.push_back(toFloat(frame.y(v.y())));
      positions.push_back(toFloat(v.z()));
    }
    std::vector<std::uint32_t> indices;
    indices.reserve(meshed[i].mesh.triangles.size() * 3);
    for (const auto& t : meshed[i].mesh.triangles) {
      for (int c : t) indices.push_back(static_cast<std::uint32_t>(c));
    }
    out.push_back({{"name", meshed[i].name},
                   {"model", z.range().name()},
                   {"center", {z.center().x(), z.center().y()}},
                   {"params", modelParams(z.range())},
                   {"max_range", z.maxRange()},
                   {"rho", base64Array(rho)},
                   {"mesh", {{"triangles", meshed[i].mesh.triangles.size()},
                             {"positions", base64Array(positions)},
                             {"indices", base64Array(indices)}}}});
  }
  return out;
}

nlohmann::json pathJson(const NamedPathRecord& named, const geometry::Scenario& scenario, const PageFrame& frame) {
  const geometry::ControlPath& path = named.record->path;
  const double length = path.length();
  const double v = scenario.vehicle.speed;
  const double step = std::min(path.turn_radius / 25.0, length / 200.0);
  std::size_t count = 2;
  if (step > 0.0) count = static_cast<std::size_t>(std::min<double>(std::ceil(length / step) + 1.0, kMaxPathSamples));
  std::vector<float> states;
  std::vector<std::int32_t> closest_zone;
  std::vector<float> closest_ratio;
  // The exact states, walking the pieces once (ControlPath::stateAt walks them from the start).
  const std::vector<geometry::MotionPiece> pieces = path.pieces();
  std::size_t piece = 0;
  double piece_start = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    const double s = length * static_cast<double>(k) / static_cast<double>(count - 1);
    while (piece + 1 < pieces.size() && s > piece_start + pieces[piece].length) piece_start += pieces[piece++].length;
    const geometry::LiftedState q =
        pieces.empty() ? path.start : pieces[piece].stateAt(std::clamp(s - piece_start, 0.0, pieces[piece].length));
    for (double c : {s / v, frame.x(q.x), frame.y(q.y), q.psi}) states.push_back(toFloat(c));
    // The zone the aircraft is closest to in the threat's own measure: the smallest d/ρ(ψ − λ)
    // (≤ 1 inside). A zone farther than best·ρ_max cannot beat the best so far.
    std::int32_t best = -1;
    double best_ratio = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < scenario.zones.size(); ++i) {
      const geometry::EngagementZone& z = scenario.zones[i];
      const double d = z.distance(q);
      if (best >= 0 && d > best_ratio * z.maxRange()) continue;
      const double rho = z.threatRange(q);
      const double ratio = d == 0.0 ? 0.0 : (rho > 0.0 ? d / rho : std::numeric_limits<double>::infinity());
      if (best < 0 || ratio < best_ratio) {
        best = static_cast<std::int32_t>(i);
        best_ratio = ratio;
      }
    }
    closest_zone.push_back(best);
    closest_ratio.push_back(toFloat(best_ratio));
  }
  // The page says whether the path passes the independent verifier against this scenario (a
  // path may be shown to see where it fails).
  const geometry::VerificationReport report = geometry::verifyPath(path, scenario);
  // The certified path margin against this scenario's zones (docs/risk.md): dimensionless.
  const double margin = geometry::computePathRisk(scenario, path).margin;
  return {{"name", named.name},
          {"verified", report.valid},
          {"problem", report.valid ? nlohmann::json(nullptr) : nlohmann::json(report.problems.front())},
          {"planner", named.record->planner},
          {"checker", named.record->checker},
          {"length", length},
          {"duration", length / v},
          {"margin", std::isfinite(margin) ? nlohmann::json(margin) : nlohmann::json(nullptr)},
          {"samples", count},
          {"states", base64Array(states)},
          {"closest_zone", base64Array(closest_zone)},
          {"closest_ratio", base64Array(closest_ratio)}};
}

/// Throws InputError(file, FIELD, ...) unless the record was planned for `scenario`.
void requireMatchingScenario(const planner::PathRecord& record, const geometry::Scenario& scenario,
                             const std::string& file) {
  const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(b)); };
  const auto same_heading = [](double a, double b) {
    return std::abs(geometry::wrapToPi(a - b)) <= 1e-9;
  };
  const geometry::LiftedState& s = record.path.start;
  if (!near(s.x, scenario.start.x) || !near(s.y, scenario.start.y) || !same_heading(s.psi, scenario.start.psi)) {
    throw InputError(file, "start", "is not the scenario's start: the path was planned for another scenario");
  }
  const geometry::Goal& g = record.goal;
  if (!near(g.position.x(), scenario.goal.position.x()) || !near(g.position.y(), scenario.goal.position.y()) ||
      g.heading.has_value() != scenario.goal.heading.has_value() ||
      (g.heading && !same_heading(*g.heading, *scenario.goal.heading))) {
    throw InputError(file, "goal", "is not the scenario's goal: the path was planned for another scenario");
  }
  if (!near(record.path.turn_radius, scenario.vehicle.turn_radius)) {
    throw InputError(file, "turn_radius", "is not the scenario's turn radius: the path was planned for another scenario");
  }
}

}  // namespace

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t n = (static_cast<unsigned char>(bytes[i]) << 16) |
                            (static_cast<unsigned char>(bytes[i + 1]) << 8) | static_cast<unsigned char>(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += k[(n >> s) & 63u];
  }
  if (i < bytes.size()) {
    std::uint32_t n = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += k[(n >> 18) & 63u];
    out += k[(n >> 12) & 63u];
    out += i + 1 < bytes.size() ? k[(n >> 6) & 63u] : '=';
    out += '=';
  }
  return out;
}

void checkViewOutput(const std::string& output, const std::string& option) {
  // The one output rule of every ezlift output (io/text_file.h), after the extension.
  if (io::checkOutputFile(output, option) == io::OutputKind::kInPlace) return;
  const std::string ext = fs::path(output).extension().string();
  if (ext != ".html" && ext != ".htm") throw InputError(output, option, "must end in .html");
}

void checkViewScenario(const geometry::Scenario& scenario, const std::string& source, double mesh_max_error) {
  if (!std::isfinite(mesh_max_error) || mesh_max_error <= 0.0) {
    throw InputError("<argument>", "--mesh-max-error", "must be a finite number > 0");
  }
  const meshes::ZoneMeshOptions mesh_options{mesh_max_error};
  meshes::requireMeshableZones(scenario.zones, mesh_options, source);
  if (!scenario.zones.empty()) {
    const std::size_t triangles = meshes::estimateZoneMeshTriangles(scenario.zones, mesh_options);
    if (triangles > kMaxViewTriangles) {
      throw InputError(source, "zones", "the page would hold about " + std::to_string(triangles) +
                                            " triangles (at most " + std::to_string(kMaxViewTriangles) +
                                            "): raise --mesh-max-error");
    }
  }
}

int writeViewPage(const std::string& output, const geometry::Scenario& scenario, const std::string& source,
                  const std::vector<NamedPathRecord>& paths, double mesh_max_error, const std::string& title) {
  checkViewScenario(scenario, source, mesh_max_error);

  // The page's code and three.js: a missing file is a missing dependency (exit 6), not bad input.
  const fs::path viewer = viewerDir();
  const fs::path three = threeDir();
  std::error_code ec;
  for (const fs::path& f : {viewer / "viewer.html", viewer / "ezlift_viewer.js"}) {
    if (!fs::is_regular_file(f, ec)) {
      std::cerr << "ezlift: view: the viewer is not installed (" << f.string()
                << " is missing; set EZLIFT_VIEWER_DIR to the directory of viewer.html)\n";
      return kExitMissingDependency;
    }
  }
  for (const fs::path& f : {three / "three.module.min.js", three / "OrbitControls.js"}) {
    if (!fs::is_regular_file(f, ec)) {
      std::cerr << "ezlift: view: three.js is missing (" << f.string() << "): run tools/setup.sh, which fetches three@"
                << kThreeVersion << " with npm (or set EZLIFT_THREE_DIR)\n";
      return kExitMissingDependency;
    }
  }
  const std::string tmpl = io::readTextFile((viewer / "viewer.html").string());
  const std::string module = io::readTextFile((viewer / "ezlift_viewer.js").string());
  std::string lower = module;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower.find("</script") != std::string::npos) throw std::runtime_error("ezlift_viewer.js contains </script");
  const nlohmann::json import_map = {
      {"imports",
       {{"three", "data:text/javascript;base64," + base64(io::readTextFile((three / "three.module.min.js").string()))},
        {"three/addons/controls/OrbitControls.js",
         "data:text/javascript;base64," + base64(io::readTextFile((three / "OrbitControls.js").string()))}}}};

  const PageFrame frame(scenario.domain);
  const auto state = [](const geometry::LiftedState& q) { return nlohmann::json{q.x, q.y, q.psi}; };
  nlohmann::json goal = {scenario.goal.position.x(), scenario.goal.position.y(), nullptr};
  if (scenario.goal.heading) goal[2] = *scenario.goal.heading;
  nlohmann::json data = {
      {"generator", std::string("ezlift ") + EZLIFT_VERSION},
      {"title", title},
      {"scenario", source},
      {"domain", {{"x", {scenario.domain.x_min, scenario.domain.x_max}}, {"y", {scenario.domain.y_min, scenario.domain.y_max}}}},
      {"vehicle", {{"speed", scenario.vehicle.speed}, {"turn_radius", scenario.vehicle.turn_radius}}},
      {"start", state(scenario.start)},
      {"goal", goal},
      {"mesh_max_error", mesh_max_error},
      {"frame", {{"origin", {frame.x0, frame.y0}}, {"scale", frame.scale}}},
      {"range_samples", kRangeSamples},
      {"zones", zonesJson(scenario, frame, mesh_max_error)},
      {"paths", nlohmann::json::array()}};
  for (const auto& p : paths) data["paths"].push_back(pathJson(p, scenario, frame));

  const std::string page = fillTemplate(
      tmpl, {{"GENERATOR", std::string("ezlift ") + EZLIFT_VERSION + " view, three.js " + kThreeVersion},
             {"TITLE", htmlEscape(title)},
             {"IMPORTMAP", scriptSafeJson(import_map)},
             {"DATA", scriptSafeJson(data)},
             {"VIEWER", module}});
  io::writeFileAtomically(output, page);
  return kExitOk;
}

int runView(const ViewOptions& o) {
  checkViewOutput(o.output, "--output");
  {
    std::vector<NamedOutput> inputs;
    if (o.scenario) inputs.push_back({"--scenario", *o.scenario});
    for (const auto& p : o.paths) inputs.push_back({"--path", p});
    requireOutputsAreNotInputs({{"--output", o.output}}, inputs);
  }
  if (!std::isfinite(o.mesh_max_error) || o.mesh_max_error <= 0.0) {
    throw InputError("<argument>", "--mesh-max-error", "must be a finite number > 0");
  }
  const std::string source = o.scenario.value_or("<default>");
  const geometry::Scenario scenario = o.scenario ? geometry::loadScenario(*o.scenario) : geometry::defaultScenario();
  std::vector<planner::PathRecord> records;
  std::vector<std::string> names;
  std::map<std::string, int> seen;
  for (const std::string& file : o.paths) {
    planner::PathRecord record = planner::loadPathRecord(file);
    if (record.status != "solved") {
      throw InputError(file, "status", "the path file holds no path (status \"" + record.status + "\")");
    }
    requireMatchingScenario(record, scenario, file);
    std::string name = fs::path(file).stem().string();
    if (name.empty()) name = "path";
    if (const int n = seen[name]++; n > 0) name += " (" + std::to_string(n + 1) + ")";
    records.push_back(std::move(record));
    names.push_back(name);
  }
  std::vector<NamedPathRecord> paths;
  for (std::size_t i = 0; i < records.size(); ++i) paths.push_back({names[i], &records[i]});
  std::string title = o.title.value_or("");
  if (title.empty()) {
    title = "ezlift view: " + (o.scenario ? fs::path(*o.scenario).filename().string() : std::string("default scenario"));
  }
  const int code = writeViewPage(o.output, scenario, source, paths, o.mesh_max_error, title);
  if (code == kExitOk && !o.quiet) {
    std::cerr << "ezlift view: " << scenario.zones.size() << " zones, " << paths.size() << " path"
              << (paths.size() == 1 ? "" : "s") << " -> " << o.output << "\n";
  }
  return code;
}

}  // namespace ezlift::cli
