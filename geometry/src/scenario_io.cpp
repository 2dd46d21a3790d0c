#include "ezlift/geometry/scenario_io.h"
#include "ezlift/io/atomic_file.h"
#include "ezlift/io/input_error.h"
#include "ezlift/io/strict_json.h"
#include "ezlift/io/text_file.h"


#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <set>
#include <system_error>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/bez_range.h"
#include "ezlift/geometry/cardioid_range.h"
#include "ezlift/geometry/table_range.h"
#include "ezlift/geometry/dubins.h"

namespace ezlift::geometry {
namespace {

using Json = nlohmann::json;
using io::childIndex;
using io::childKey;
using io::displayPath;

[[noreturn]] void fail(const std::string& file, const std::string& field, const std::string& reason) {
  io::failInput(file, field, reason);
}

/// Shortest text that reads back as the same double (nlohmann's number output); "nan"/"inf"
/// for non-finite values, which JSON cannot represent.
std::string formatNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return Json(v).dump();
}

std::string formatInterval(double a, double b) {
  return "[" + formatNumber(a) + ", " + formatNumber(b) + "]";
}

std::string describeDomain(const Domain& d) {
  return formatInterval(d.x_min, d.x_max) + " x " + formatInterval(d.y_min, d.y_max);
}

// ---- typed access with field names -------------------------------------------------------

std::string typeName(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return "a boolean";
    case Json::value_t::string: return "a string";
    case Json::value_t::array: return "an array";
    case Json::value_t::object: return "an object";
    default: return "a number";
  }
}

class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}

  [[noreturn]] void fail(const std::string& path, const std::string& reason) const {
    geometry::fail(source_, displayPath(path), reason);
  }

  /// Checks that `j` is an object with all of `required`, and no key outside required ∪
  /// optional.
  void object(const Json& j, const std::string& path, const std::vector<const char*>& required,
              const std::vector<const char*>& optional = {}) const {
    if (!j.is_object()) fail(path, "expected an object, got " + typeName(j));
    auto allowed = [&](const std::string& k) {
      for (const char* r : required) {
        if (k == r) return true;
      }
      for (const char* o : optional) {
        if (k == o) return true;
      }
      return false;
    };
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!allowed(it.key())) {
        std::string list;
        for (const char* r : required) list += (list.empty() ? "" : ", ") + std::string(r);
        for (const char* o : optional) list += (list.empty() ? "" : ", ") + std::string(o);
        fail(childKey(path, it.key()), "unknown key (allowed: " + list + ")");
      }
    }
    for (const char* r : required) {
      if (!j.contains(r)) fail(childKey(path, r), "missing required key");
    }
  }

  double number(const Json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "expected a number, got " + typeName(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "number is not finite");
    return v;
  }

  /// A fixed-length array; element i goes through number() (null allowed for the last element
  /// when `last_nullable`: returned as NaN).
  std::vector<double> numbers(const Json& j, const std::string& path, std::size_t n,
                              bool last_nullable = false) const {
    const std::string what = "expected an array of " + std::to_string(n) + " numbers";
    if (!j.is_array()) fail(path, what + ", got " + typeName(j));
    if (j.size() != n) {
      fail(path, what + ", got " + std::to_string(j.size()) +
                     (j.size() == 1 ? " element" : " elements"));
    }
    std::vector<double> out(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (last_nullable && i + 1 == n && j[i].is_null()) {
        out[i] = std::nan("");
      } else {
        out[i] = number(j[i], childIndex(path, i));
      }
    }
    return out;
  }

  const std::string& source() const { return source_; }

 private:
  const std::string& source_;
};

// ---- semantic checks shared by the parser and validateScenario ---------------------------

void checkDomain(const Domain& d, const std::string& src) {
  auto axis = [&](const char* field, double lo, double hi, double extent, double mid) {
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      fail(src, field, "bounds must be finite, got " + formatInterval(lo, hi));
    }
    if (!(lo < hi)) {
      fail(src, field,
           "lower bound must be less than upper bound, got " + formatInterval(lo, hi) +
               " (the domain needs a positive area)");
    }
    if (!std::isfinite(extent) || !std::isfinite(mid)) {
      fail(src, field, "extent of " + formatInterval(lo, hi) + " overflows a double");
    }
    // OMPL needs 1% of the extent above machine epsilon, and the verifier's absolute
    // tolerances (1e-6 LU at the goal, 1e-9 LU at the boundary) need lengths well above them.
    if (!(extent >= kMinDomainExtent)) {
      fail(src, field,
           "extent " + formatNumber(extent) + " of " + formatInterval(lo, hi) + " is below the supported minimum " +
               formatNumber(kMinDomainExtent) + " LU");
    }
  };
  axis("domain.x", d.x_min, d.x_max, d.width(), d.center().x());
  axis("domain.y", d.y_min, d.y_max, d.height(), d.center().y());
}

void checkPositive(double v, const std::string& src, const char* field) {
  if (!std::isfinite(v)) fail(src, field, "must be finite, got " + formatNumber(v));
  if (!(v > 0.0)) fail(src, field, "must be > 0, got " + formatNumber(v));
}

void checkVehicle(const Vehicle& v, const Domain& d, const std::string& src) {
  checkPositive(v.speed, src, "vehicle.speed");
  checkPositive(v.turn_radius, src, "vehicle.turn_radius");
  // The Dubins solver works in units of R: 1/R and every in-domain distance / R must be finite
  // (a subnormal R, found by fuzzing `plan`, made the solver throw from inside OMPL's planner).
  if (!(v.turn_radius >= kMinDubinsTurnRadius)) {
    fail(src, "vehicle.turn_radius",
         "must be at least " + formatNumber(kMinDubinsTurnRadius) + " (1/R must be finite), got " +
             formatNumber(v.turn_radius));
  }
  if (v.turn_radius > kMaxDubinsTurnRadius) {
    fail(src, "vehicle.turn_radius",
         "must be at most " + formatNumber(kMaxDubinsTurnRadius) + " (a turn's length 2πR must be finite), got " +
             formatNumber(v.turn_radius));
  }
  const double diagonal = std::hypot(d.width(), d.height());
  if (!std::isfinite(diagonal / v.turn_radius)) {
    fail(src, "vehicle.turn_radius",
         formatNumber(v.turn_radius) + " is too small for the domain: its diagonal " + formatNumber(diagonal) +
             " divided by it overflows a double");
  }
  // Every shortest Dubins path between two states of the domain is shorter than the diagonal
  // plus 6πR and stays within that of its start; the solver refuses a path that could leave
  // the range of a double (found by fuzzing it). Half of DBL_MAX leaves room for rounding and
  // for sums of a few such lengths.
  const double extent = std::max({std::abs(d.x_min), std::abs(d.x_max), std::abs(d.y_min), std::abs(d.y_max)});
  if (!(extent + diagonal + 3.0 * kTwoPi * v.turn_radius <= 0.5 * std::numeric_limits<double>::max())) {
    fail(src, "vehicle.turn_radius",
         formatNumber(v.turn_radius) + " is too large for the domain: its largest coordinate " + formatNumber(extent) +
             " plus its diagonal " + formatNumber(diagonal) +
             " plus 6πR (where a Dubins path can reach) must stay below DBL_MAX / 2");
  }
}

void checkInDomain(double x, double y, const Domain& d, const std::string& src,
                   const char* field) {
  if (!d.contains(x, y)) {
    fail(src, field,
         "position (" + formatNumber(x) + ", " + formatNumber(y) + ") is outside the domain " +
             describeDomain(d));
  }
}

void checkStart(const LiftedState& s, const Domain& d, const std::string& src) {
  const double c[3] = {s.x, s.y, s.psi};
  for (std::size_t i = 0; i < 3; ++i) {
    if (!std::isfinite(c[i])) fail(src, childIndex("start", i), "must be finite");
  }
  checkInDomain(s.x, s.y, d, src, "start");
}

// After the start and goal are read: an R so small that rounding of their positions becomes
// heading errors cannot be planned (kMinTurnRadiusPerScale).
void checkTurnRadiusForEndpoints(const Scenario& s, const std::string& src) {
  const double min_radius = minTurnRadiusFor(s.start, s.goal.position);
  if (s.vehicle.turn_radius < min_radius) {
    fail(src, "vehicle.turn_radius",
         formatNumber(s.vehicle.turn_radius) + " is too small for the start and goal: below " +
             formatNumber(kMinTurnRadiusPerScale) + " times their largest coordinate or distance (" +
             formatNumber(min_radius) + " LU), rounding of positions becomes heading errors no planned path survives");
  }
}

void checkGoal(const Goal& g, const Domain& d, const std::string& src) {
  if (!std::isfinite(g.position.x())) fail(src, "goal[0]", "must be finite");
  if (!std::isfinite(g.position.y())) fail(src, "goal[1]", "must be finite");
  if (g.heading && !std::isfinite(*g.heading)) {
    fail(src, "goal[2]", "must be finite (use null for a free terminal heading)");
  }
  checkInDomain(g.position.x(), g.position.y(), d, src, "goal");
}

void checkZoneCount(std::size_t n, const std::string& src) {
  if (n > kMaxScenarioZones) {
    fail(src, "zones",
         "too many zones: " + std::to_string(n) + " (limit " + std::to_string(kMaxScenarioZones) +
             ")");
  }
}

/// r_max / r_min of zone `i` (the cardioid's parameters, or a general model's max/min range).
void checkZoneRanges(std::size_t i, double r_max, double r_min, const std::string& src) {
  const std::string base = childIndex("zones", i);
  const std::string f_max = base + ".r_max";
  const std::string f_min = base + ".r_min";
  if (!std::isfinite(r_max)) fail(src, f_max, "must be finite, got " + formatNumber(r_max));
  if (r_max == 0.0) {
    fail(src, f_max, "must be > 0, got 0 (a zero-range zone is degenerate; omit the zone)");
  }
  if (!(r_max > 0.0)) fail(src, f_max, "must be > 0, got " + formatNumber(r_max));
  if (!std::isfinite(r_min)) fail(src, f_min, "must be finite, got " + formatNumber(r_min));
  if (r_min < 0.0) fail(src, f_min, "must be >= 0, got " + formatNumber(r_min));
  if (r_min > r_max) {
    fail(src, f_min,
         "must not exceed r_max, got r_min = " + formatNumber(r_min) +
             " > r_max = " + formatNumber(r_max));
  }
}

void checkZoneCenter(std::size_t i, const Eigen::Vector2d& c, const std::string& src) {
  if (!c.allFinite()) fail(src, childIndex("zones", i) + ".center", "must be finite");
}

// ---- JSON sections --------------------------------------------------------------------------

Domain readDomain(const Reader& r, const Json& j) {
  r.object(j, "domain", {"x", "y"});
  const auto x = r.numbers(j["x"], "domain.x", 2);
  const auto y = r.numbers(j["y"], "domain.y", 2);
  Domain d;
  d.x_min = x[0];
  d.x_max = x[1];
  d.y_min = y[0];
  d.y_max = y[1];
  checkDomain(d, r.source());
  return d;
}

Vehicle readVehicle(const Reader& r, const Json& j, const Domain& d) {
  r.object(j, "vehicle", {"speed", "turn_radius"});
  Vehicle v;
  v.speed = r.number(j["speed"], "vehicle.speed");
  v.turn_radius = r.number(j["turn_radius"], "vehicle.turn_radius");
  checkVehicle(v, d, r.source());
  return v;
}

/// The keys every zone model shares besides its centre: `range_sigma` (σ ≥ 0 of the uncertain
/// range factor, path_risk.h).
EngagementZone withRangeSigma(const Reader& r, const Json& j, const std::string& path, const EngagementZone& zone) {
  if (!j.contains("range_sigma")) return zone;
  const std::string field = path + ".range_sigma";
  const double sigma = r.number(j["range_sigma"], field);
  if (!std::isfinite(sigma) || sigma < 0.0) r.fail(field, "must be a finite number >= 0, got " + formatNumber(sigma));
  if (sigma > 1e6) r.fail(field, "must be <= 1e6, got " + formatNumber(sigma));
  return EngagementZone(zone.center(), zone.rangePtr(), sigma);
}

// ---- zones: the keys of each range model ----------------------------------------------------

/// The keys of one range model in a zone object.
struct ModelKeys {
  const char* name;
  std::vector<const char*> required;
  std::vector<const char*> optional;
};

const std::vector<ModelKeys>& modelKeys() {
  static const std::vector<ModelKeys> keys = {
      {"cardioid", {"r_max"}, {"r_min"}},
      {"bez", {"pursuer_range", "speed_ratio"}, {"capture_radius"}},
      {"table", {"ranges"}, {}},
  };
  return keys;
}

std::string supportedModels() {
  std::string list;
  for (const auto& m : modelKeys()) list += (list.empty() ? "" : ", ") + std::string(m.name);
  return list;
}

/// A key of some model other than `model`, or nullptr.
const char* otherModelOwning(const std::string& key, const std::string& model) {
  for (const auto& m : modelKeys()) {
    if (m.name == model) continue;
    for (const auto* list : {&m.required, &m.optional}) {
      for (const char* k : *list) {
        if (key == k) return m.name;
      }
    }
  }
  return nullptr;
}

std::shared_ptr<const RangeModel> readCardioid(const Reader& r, const Json& j, std::size_t i,
                                               const std::string& path) {
  const double r_max = r.number(j["r_max"], path + ".r_max");
  const double r_min = j.contains("r_min") ? r.number(j["r_min"], path + ".r_min") : 0.0;
  checkZoneRanges(i, r_max, r_min, r.source());
  return std::make_shared<const CardioidRange>(r_max, r_min);
}

std::shared_ptr<const RangeModel> readBez(const Reader& r, const Json& j, const std::string& path) {
  const std::string f_range = path + ".pursuer_range", f_ratio = path + ".speed_ratio",
                    f_capture = path + ".capture_radius";
  const double range = r.number(j["pursuer_range"], f_range);
  const double ratio = r.number(j["speed_ratio"], f_ratio);
  const double capture = j.contains("capture_radius") ? r.number(j["capture_radius"], f_capture) : 0.0;
  if (range == 0.0) r.fail(f_range, "must be > 0, got 0 (a zero-range zone is degenerate; omit the zone)");
  if (!(range > 0.0)) r.fail(f_range, "must be > 0, got " + formatNumber(range));
  if (!(ratio > 0.0 && ratio < 1.0)) {
    r.fail(f_ratio, "must lie in (0, 1) (aircraft speed / pursuer speed), got " + formatNumber(ratio));
  }
  if (!(capture >= 0.0)) r.fail(f_capture, "must be >= 0, got " + formatNumber(capture));
  if (!std::isfinite(range * (1.0 + ratio) + capture)) {
    r.fail(f_range, "the largest range R(1 + μ) + r overflows a double");
  }
  return std::make_shared<const BezRange>(range, ratio, capture);
}

std::shared_ptr<const RangeModel> readTable(const Reader& r, const Json& j, const std::string& path) {
  const std::string field = path + ".ranges";
  const Json& a = j["ranges"];
  const std::string what = "expected an array of 2 to " + std::to_string(kMaxTableRangeSamples) + " numbers";
  if (!a.is_array()) r.fail(field, what + ", got " + typeName(a));
  if (a.size() < 2 || a.size() > kMaxTableRangeSamples) {
    r.fail(field, what + ", got " + std::to_string(a.size()) + (a.size() == 1 ? " element" : " elements"));
  }
  std::vector<double> ranges(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    const std::string fk = childIndex(field, k);
    ranges[k] = r.number(a[k], fk);
    if (!(ranges[k] >= 0.0)) r.fail(fk, "must be >= 0, got " + formatNumber(ranges[k]));
  }
  if (!(*std::max_element(ranges.begin(), ranges.end()) > 0.0)) {
    r.fail(field, "all samples are 0 (a zero-range zone is degenerate; omit the zone)");
  }
  const double h = kPi / static_cast<double>(ranges.size() - 1);
  for (std::size_t k = 0; k + 1 < ranges.size(); ++k) {
    if (!std::isfinite((ranges[k + 1] - ranges[k]) / h)) {
      r.fail(childIndex(field, k + 1), "the slope from the previous sample overflows a double");
    }
  }
  return std::make_shared<const TableRange>(std::move(ranges));
}

EngagementZone readZone(const Reader& r, const Json& j, std::size_t i) {
  const std::string path = childIndex("zones", i);
  if (!j.is_object()) r.fail(path, "expected an object, got " + typeName(j));

  // Keys common to every model (center, model): listed here and read below, once, before the
  // model's own keys. A new common key goes into these two lists and is read next to "center".
  std::vector<const char*> common_required = {"center"};
  std::vector<const char*> common_optional = {"model", "range_sigma"};
  std::string model = "cardioid";  // an absent "model" means the cardioid
  if (j.contains("model")) {
    const Json& m = j["model"];
    const std::string field = path + ".model";
    if (!m.is_string()) r.fail(field, "expected a string, got " + typeName(m));
    model = m.get<std::string>();
  }
  const ModelKeys* keys = nullptr;
  for (const auto& m : modelKeys()) {
    if (m.name == model) keys = &m;
  }
  if (keys == nullptr) {
    r.fail(path + ".model", "unknown model \"" + io::oneLine(model) + "\" (supported: " + supportedModels() + ")");
  }
  // A zone holds the common keys and its own model's keys only.
  std::vector<const char*> required = common_required, optional = keys->optional;
  required.insert(required.end(), keys->required.begin(), keys->required.end());
  optional.insert(optional.end(), common_optional.begin(), common_optional.end());
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (const char* owner = otherModelOwning(it.key(), model)) {
      bool own = false;
      for (const char* k : required) own = own || it.key() == k;
      for (const char* k : optional) own = own || it.key() == k;
      if (!own) {
        r.fail(childKey(path, it.key()), "is a key of model \"" + std::string(owner) + "\", not of this zone's model \"" +
                                             model + "\"");
      }
    }
  }
  r.object(j, path, required, optional);
  const auto c = r.numbers(j["center"], path + ".center", 2);
  const Eigen::Vector2d center(c[0], c[1]);
  checkZoneCenter(i, center, r.source());
  // (further common keys are read here: range_sigma, by withRangeSigma below)

  // The model's own keys.
  std::shared_ptr<const RangeModel> range;
  if (model == "cardioid") {
    range = readCardioid(r, j, i, path);
  } else if (model == "bez") {
    range = readBez(r, j, path);
  } else {
    range = readTable(r, j, path);
  }
  return withRangeSigma(r, j, path, EngagementZone(center, std::move(range)));
}

// ---- writing --------------------------------------------------------------------------------

std::string arrayText(std::initializer_list<double> values) {
  std::string out = "[";
  bool first = true;
  for (const double v : values) {
    if (!first) out += ", ";
    out += Json(v).dump();
    first = false;
  }
  return out + "]";
}

}  // namespace

Scenario parseScenario(const std::string& json_text, const std::string& source_name) {
  const Json root = io::parseStrictJson(json_text, source_name, {64, kMaxScenarioZones});
  const Reader r(source_name);
  r.object(root, "", {"domain", "vehicle", "start", "goal", "zones"});

  Scenario s;
  s.domain = readDomain(r, root["domain"]);
  s.vehicle = readVehicle(r, root["vehicle"], s.domain);

  const auto start = r.numbers(root["start"], "start", 3);
  s.start = LiftedState{start[0], start[1], start[2]};
  checkStart(s.start, s.domain, source_name);

  const auto goal = r.numbers(root["goal"], "goal", 3, /*last_nullable=*/true);
  s.goal.position = Eigen::Vector2d(goal[0], goal[1]);
  if (root["goal"][2].is_null()) {
    s.goal.heading = std::nullopt;
  } else {
    s.goal.heading = goal[2];
  }
  checkGoal(s.goal, s.domain, source_name);
  checkTurnRadiusForEndpoints(s, source_name);

  const Json& zones = root["zones"];
  if (!zones.is_array()) r.fail("zones", "expected an array of zones, got " + typeName(zones));
  checkZoneCount(zones.size(), source_name);
  s.zones.reserve(zones.size());
  for (std::size_t i = 0; i < zones.size(); ++i) s.zones.push_back(readZone(r, zones[i], i));
  return s;
}

Scenario loadScenario(const std::string& path) {
  return parseScenario(io::readTextFile(path, kMaxScenarioFileBytes), path);
}

double minTurnRadiusFor(const LiftedState& start, const Eigen::Vector2d& goal) {
  const double scale = std::max({std::abs(start.x), std::abs(start.y), std::abs(goal.x()), std::abs(goal.y()),
                                 std::hypot(goal.x() - start.x, goal.y() - start.y)});
  return kMinTurnRadiusPerScale * scale;
}

void validateScenario(const Scenario& s, const std::string& source_name) {
  checkDomain(s.domain, source_name);
  checkVehicle(s.vehicle, s.domain, source_name);
  checkStart(s.start, s.domain, source_name);
  checkGoal(s.goal, s.domain, source_name);
  checkTurnRadiusForEndpoints(s, source_name);
  checkZoneCount(s.zones.size(), source_name);
  for (std::size_t i = 0; i < s.zones.size(); ++i) {
    const EngagementZone& z = s.zones[i];
    checkZoneCenter(i, z.center(), source_name);
    checkZoneRanges(i, z.range().maxRange(), z.range().minRange(), source_name);
  }
}

std::string scenarioToJson(const Scenario& s) {
  const std::string src = "<scenario>";
  validateScenario(s, src);
  std::string out = "{\n";
  out += "  \"domain\": {\"x\": " + arrayText({s.domain.x_min, s.domain.x_max}) +
         ", \"y\": " + arrayText({s.domain.y_min, s.domain.y_max}) + "},\n";
  out += "  \"vehicle\": {\"speed\": " + Json(s.vehicle.speed).dump() +
         ", \"turn_radius\": " + Json(s.vehicle.turn_radius).dump() + "},\n";
  out += "  \"start\": " + arrayText({s.start.x, s.start.y, s.start.psi}) + ",\n";
  out += "  \"goal\": [" + Json(s.goal.position.x()).dump() + ", " +
         Json(s.goal.position.y()).dump() + ", " +
         (s.goal.heading ? Json(*s.goal.heading).dump() : std::string("null")) + "],\n";
  if (s.zones.empty()) {
    out += "  \"zones\": []\n";
  } else {
    out += "  \"zones\": [\n";
    for (std::size_t i = 0; i < s.zones.size(); ++i) {
      const EngagementZone& z = s.zones[i];
      out += "    {\"center\": " + arrayText({z.center().x(), z.center().y()});
      if (const auto* cardioid = dynamic_cast<const CardioidRange*>(&z.range())) {
        out += ", \"r_max\": " + Json(cardioid->rMax()).dump() + ", \"r_min\": " + Json(cardioid->rMin()).dump() +
               ", \"model\": \"cardioid\"";
      } else if (const auto* bez = dynamic_cast<const BezRange*>(&z.range())) {
        out += ", \"model\": \"bez\", \"pursuer_range\": " + Json(bez->pursuerRange()).dump() +
               ", \"speed_ratio\": " + Json(bez->speedRatio()).dump() +
               ", \"capture_radius\": " + Json(bez->captureRadius()).dump();
      } else if (const auto* table = dynamic_cast<const TableRange*>(&z.range())) {
        out += ", \"model\": \"table\", \"ranges\": [";
        for (std::size_t k = 0; k < table->ranges().size(); ++k) {
          out += (k ? ", " : "") + Json(table->ranges()[k]).dump();
        }
        out += "]";
      } else {
        fail(src, childIndex("zones", i) + ".model",
             "range model \"" + z.range().name() + "\" cannot be written (supported: " + supportedModels() + ")");
      }
      if (z.rangeSigma() > 0.0) out += ", \"range_sigma\": " + Json(z.rangeSigma()).dump();
      out += "}";
      out += (i + 1 < s.zones.size()) ? ",\n" : "\n";
    }
    out += "  ]\n";
  }
  out += "}\n";
  return out;
}

void saveScenario(const Scenario& scenario, const std::string& path) {
  io::writeFileAtomically(path, scenarioToJson(scenario));  // throws before touching the disk if invalid
}

}  // namespace ezlift::geometry
