#include "ezlift/study/monte_carlo_protocol.h"

#include "ezlift/geometry/bez_range.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ezlift/io/input_error.h"
#include "ezlift/geometry/scenario_generator.h"
#include "ezlift/io/strict_json.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/meshes/zone_meshes.h"
#include "ezlift/planner/planner_factory.h"
#include "ezlift/planner/planner_kind.h"

namespace ezlift::study {

using Json = nlohmann::json;

namespace {

constexpr const char* kDiscreteSuffix = "+discrete";
constexpr char kParamSeparator = ':';

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::string item;
  std::stringstream in(text);
  while (std::getline(in, item, ',')) out.push_back(item);
  if (!text.empty() && text.back() == ',') out.emplace_back();
  return out;
}

// SplitMix64's output function (Steele, Lea & Flood 2014): a bijective 64-bit mix.
std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

double parseNumber(const std::string& text, const std::string& field, const std::string& what) {
  if (text.empty()) throw InputError("<argument>", field, "empty entry in " + what);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE) {
    throw InputError("<argument>", field, "'" + text + "' is not a number");
  }
  return v;
}

Budget parseOneBudget(const std::string& text, BudgetUnit unit, const std::string& field) {
  const double v = parseNumber(text, field, "the budget list");
  if (!std::isfinite(v) || v <= 0.0) throw InputError("<argument>", field, "budget '" + text + "' must be > 0");
  if (unit == BudgetUnit::kIterations && (v != std::floor(v) || v > 1e15)) {
    throw InputError("<argument>", field, "iteration budget '" + text + "' must be a whole number in [1, 1e15]");
  }
  if (unit == BudgetUnit::kSeconds && v > 1e6) throw InputError("<argument>", field, "budget '" + text + "' exceeds 1e6 s");
  return {text, v};
}

// A configuration's identity: its name, motion validation and parameters sorted by key, with
// numbers as the values they denote ("0.05" = "5e-2") and booleans as 0 / 1. A parameter set to
// its default still differs from one left out (the defaults are the planner's, not known here).
std::string canonicalConfiguration(const PlannerVariant& v) {
  std::vector<planner::PlannerParam> params = v.params;
  for (auto& [key, value] : params) {
    if (value == "true") value = "1";
    if (value == "false") value = "0";
    char* end = nullptr;
    const double x = std::strtod(value.c_str(), &end);
    if (!value.empty() && end == value.c_str() + value.size()) {
      std::ostringstream out;
      out.precision(17);
      out << x;
      value = out.str();
    }
  }
  std::sort(params.begin(), params.end());
  std::string out = v.name + (v.validation == planner::MotionValidation::kDiscrete ? "+discrete" : "");
  for (const auto& [key, value] : params) out += ":" + key + "=" + value;
  return out;
}

const char* unitName(BudgetUnit u) { return u == BudgetUnit::kSeconds ? "seconds" : "iterations"; }

}  // namespace

PlannerVariant parsePlannerVariant(const std::string& text, const std::string& field) {
  if (std::any_of(text.begin(), text.end(), [](unsigned char c) { return std::isspace(c) || c == '/' || c == ','; })) {
    throw InputError("<argument>", field, "planner variant '" + text + "' contains a space, '/' or ','");
  }
  // NAME[+discrete][:KEY=VALUE]...
  const std::size_t colon = text.find(kParamSeparator);
  const std::string head = text.substr(0, colon);
  PlannerVariant v;
  v.name = head;
  const std::string suffix = kDiscreteSuffix;
  if (head.size() > suffix.size() && head.compare(head.size() - suffix.size(), suffix.size(), suffix) == 0) {
    v.name = head.substr(0, head.size() - suffix.size());
    v.validation = planner::MotionValidation::kDiscrete;
  } else if (head.find('+') != std::string::npos) {
    throw InputError("<argument>", field, "unknown planner variant '" + text + "' (the only suffix is +discrete)");
  }
  const auto& names = planner::plannerNames();
  if (std::find(names.begin(), names.end(), v.name) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw InputError("<argument>", field, "unknown planner '" + v.name + "' (known: " + known + ", each optionally +discrete)");
  }
  for (std::size_t at = colon; at != std::string::npos;) {
    const std::size_t next = text.find(kParamSeparator, at + 1);
    const std::string item = text.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw InputError("<argument>", field, "planner variant '" + text + "': expected KEY=VALUE after ':', got '" + item + "'");
    }
    const std::string key = item.substr(0, eq);
    for (const auto& p : v.params) {
      if (p.first == key) throw InputError("<argument>", field, "planner variant '" + text + "' sets '" + key + "' twice");
    }
    v.params.emplace_back(key, item.substr(eq + 1));
    at = next;
  }
  if (!v.params.empty()) {
    try {
      planner::checkPlannerParams(v.name, v.params);
    } catch (const InputError& e) {
      throw InputError("<argument>", field, "planner variant '" + text + "': " + e.reason());
    }
  }
  return v;
}

bool budgetsFromOneRun(const std::string& planner_name) { return planner_name != "prmstar"; }

double MonteCarloProtocol::maxBudget() const {
  double m = 0.0;
  for (const auto& b : budgets) m = std::max(m, b.value);
  return m;
}

std::vector<Budget> parseBudgets(const std::string& text, BudgetUnit unit, const std::string& field) {
  if (text.empty()) throw InputError("<argument>", field, "expected a comma-separated list of budgets");
  std::vector<Budget> out;
  for (const auto& item : splitList(text)) {
    Budget b = parseOneBudget(item, unit, field);
    for (const auto& o : out) {
      if (o.value == b.value) throw InputError("<argument>", field, "budgets '" + o.key + "' and '" + b.key + "' are equal");
    }
    out.push_back(std::move(b));
  }
  return out;
}

std::vector<unsigned int> parseThreadCounts(const std::string& text, const std::string& field) {
  const std::string range = "an integer in [0, " + std::to_string(planner::kMaxPlanThreads) + "] (0: all hardware threads)";
  if (text.empty()) throw InputError("<argument>", field, "expected a comma-separated list of thread counts, each " + range);
  std::vector<unsigned int> out;
  bool any_zero = false;
  for (const auto& item : splitList(text)) {
    const bool digits = !item.empty() && item.size() <= 4 && item.find_first_not_of("0123456789") == std::string::npos;
    if (!digits || std::stoul(item) > planner::kMaxPlanThreads) {
      throw InputError("<argument>", field, "'" + item + "' is not " + range);
    }
    unsigned int k = static_cast<unsigned int>(std::stoul(item));
    if (k == 0) {
      k = planner::hardwarePlanThreads();
      any_zero = true;
    }
    if (std::find(out.begin(), out.end(), k) != out.end()) {
      throw InputError("<argument>", field, "thread count " + std::to_string(k) + " is listed twice" +
                                                (any_zero ? " (0 resolves to " + std::to_string(k) + " here)" : std::string()));
    }
    out.push_back(k);
  }
  return out;
}

bool runsOnThreads(const std::string& variant) {
  const planner::PlannerKindInfo* kind = planner::findPlannerKind(parsePlannerVariant(variant).name);
  return kind && kind->portfolio;
}

void validateProtocol(const MonteCarloProtocol& p) {
  const auto fail = [](const std::string& field, const std::string& reason) { throw InputError("<argument>", field, reason); };
  if (p.zones.empty()) fail("--zones", "expected at least one zone count");
  std::set<int> zones;
  for (int n : p.zones) {
    if (n < 0 || static_cast<std::size_t>(n) > geometry::kMaxScenarioZones) {
      fail("--zones", "zone count " + std::to_string(n) + " is outside [0, " + std::to_string(geometry::kMaxScenarioZones) + "]");
    }
    if (!zones.insert(n).second) fail("--zones", "zone count " + std::to_string(n) + " is listed twice");
  }
  if (p.scenarios < 1 || p.scenarios > 1000000) fail("--scenarios", "must be in [1, 1000000]");
  if (p.budgets.empty()) fail("--budgets", "expected at least one budget");
  for (const auto& b : p.budgets) (void)parseOneBudget(b.key, p.unit, "--budgets");
  for (std::size_t i = 0; i < p.budgets.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (p.budgets[i].value == p.budgets[j].value) fail("--budgets", "budgets '" + p.budgets[j].key + "' and '" + p.budgets[i].key + "' are equal");
    }
  }
  (void)parseOneBudget(p.filter_budget.key, p.unit, "--filter-budget");
  if (p.planners.empty()) fail("--planners", "expected at least one planner");
  std::map<std::string, std::string> seen_configurations;  // canonical form → as written
  for (const auto& pl : p.planners) {
    const auto [it, fresh] = seen_configurations.try_emplace(canonicalConfiguration(parsePlannerVariant(pl, "--planners")), pl);
    if (!fresh) {
      fail("--planners", it->second == pl ? "planner '" + pl + "' is listed twice"
                                          : "planner '" + pl + "' is the same configuration as '" + it->second + "'");
    }
  }
  const PlannerVariant filter = parsePlannerVariant(p.filter_planner, "--filter-planner");
  if (filter.validation != planner::MotionValidation::kPieces) fail("--filter-planner", "the reference run must use sound motion checks (no +discrete)");
  if (p.checkers.empty()) fail("--checkers", "expected at least one checker");
  std::set<std::string> seen;
  for (const auto& c : p.checkers) {
    if (c != "analytic" && c != "mesh") fail("--checkers", "must be 'analytic' or 'mesh', got '" + c + "'");
    if (!seen.insert(c).second) fail("--checkers", "checker '" + c + "' is listed twice");
  }
  if (!std::isfinite(p.max_error) || p.max_error <= 0.0) fail("--max-error", "must be a finite number > 0");
  if (p.threads.empty()) fail("--threads", "expected at least one thread count");
  for (std::size_t i = 0; i < p.threads.size(); ++i) {
    const unsigned int k = p.threads[i];
    if (k < 1 || k > planner::kMaxPlanThreads) {
      fail("--threads", "thread count " + std::to_string(k) + " is outside [1, " + std::to_string(planner::kMaxPlanThreads) + "]");
    }
    if (std::find(p.threads.begin(), p.threads.begin() + static_cast<std::ptrdiff_t>(i), k) != p.threads.begin() + static_cast<std::ptrdiff_t>(i)) {
      fail("--threads", "thread count " + std::to_string(k) + " is listed twice");
    }
    if (k > 1) {
      for (const auto& pl : p.planners) {
        if (!runsOnThreads(pl)) {
          fail("--threads", "thread count " + std::to_string(k) + " runs only " + planner::portfolioPlannerNames() + ", but --planners has '" + pl + "'");
        }
      }
    }
  }
  if (p.zone_model != "cardioid" && p.zone_model != "bez") {
    fail("--model", "unknown zone model \"" + p.zone_model + "\" (supported: cardioid, bez)");
  }
  if (p.zone_model == "bez") {
    if (!std::isfinite(p.pursuer_range) || !(p.pursuer_range > 0.0)) fail("--pursuer-range", "must be finite and > 0");
    if (!(p.speed_ratio > 0.0 && p.speed_ratio < 1.0)) fail("--speed-ratio", "must lie in (0, 1)");
    if (!std::isfinite(p.capture_radius) || !(p.capture_radius >= 0.0)) fail("--capture-radius", "must be finite and >= 0");
    if (!std::isfinite(p.pursuer_range * (1.0 + p.speed_ratio) + p.capture_radius)) {
      fail("--pursuer-range", "the largest range R(1 + mu) + r overflows a double");
    }
  }
  if (seen.count("mesh")) {
    // The largest scenario's mesh world must fit (meshes::kMaxZoneMeshTriangles), checked before
    // any trial runs rather than as a failure in every mesh trial's process.
    const int largest = *std::max_element(p.zones.begin(), p.zones.end());
    const geometry::GeneratorOptions g;  // the protocol's zones: the paper's r_max, or the model's
    const auto model = protocolZoneRange(p);
    const std::vector<geometry::EngagementZone> widest(
        static_cast<std::size_t>(largest),
        model ? geometry::EngagementZone(Eigen::Vector2d(0.5, 0.5), model)
              : geometry::EngagementZone::cardioid(Eigen::Vector2d(0.5, 0.5), g.r_max));
    std::size_t triangles = 0;
    try {
      triangles = meshes::estimateZoneMeshTriangles(widest, meshes::ZoneMeshOptions{p.max_error});
    } catch (const std::invalid_argument& e) {
      fail("--max-error", e.what());
    }
    if (triangles > meshes::kMaxZoneMeshTriangles) {
      fail("--zones", "the mesh checker cannot mesh " + std::to_string(largest) + " zones at this --max-error: about " +
                          std::to_string(triangles) + " triangles (limit " + std::to_string(meshes::kMaxZoneMeshTriangles) + ")");
    }
  }
}

std::string protocolToJson(const MonteCarloProtocol& p) {
  Json j;
  j["zones"] = p.zones;
  j["scenarios"] = p.scenarios;
  j["budgets"] = Json::array();
  for (const auto& b : p.budgets) j["budgets"].push_back(b.key);
  j["budget_unit"] = unitName(p.unit);
  j["planners"] = p.planners;
  j["checkers"] = p.checkers;
  j["seed"] = p.seed;
  j["filter_budget"] = p.filter_budget.key;
  j["filter_planner"] = p.filter_planner;
  j["max_error"] = p.max_error;
  // Absent: the reference run decides (older studies' files unchanged).
  if (p.feasibility == Feasibility::kAnySolved) j["feasibility"] = "any_solved";
  if (p.threads != std::vector<unsigned int>{1}) j["threads"] = p.threads;  // absent: [1] (older files unchanged)
  if (p.zone_model != "cardioid") {  // absent: the cardioid (older studies' files unchanged)
    j["zone_model"] = p.zone_model;
    j["pursuer_range"] = p.pursuer_range;
    j["speed_ratio"] = p.speed_ratio;
    j["capture_radius"] = p.capture_radius;
  }
  return j.dump();
}

MonteCarloProtocol protocolFromJson(const std::string& text, const std::string& source) {
  const auto fail = [&](const std::string& field, const std::string& reason) -> void { throw InputError(source, field, reason); };
  const Json j = io::parseStrictJson(text, source);  // duplicate keys, 1e400, trailing text: errors
  if (!j.is_object()) fail("(root)", "expected an object");
  static const std::set<std::string> keys = {"zones", "scenarios", "budgets", "budget_unit", "planners", "checkers",
                                             "seed", "filter_budget", "filter_planner", "max_error"};
  static const std::set<std::string> model_keys = {"zone_model", "pursuer_range", "speed_ratio", "capture_radius"};
  for (const auto& [k, v] : j.items()) {
    (void)v;
    if (!keys.count(k) && !model_keys.count(k) && k != "feasibility" && k != "threads") fail(io::childKey("", k), "unknown key");
  }
  if (j.contains("zone_model")) {
    for (const auto& k : model_keys) {
      if (!j.contains(k)) fail(k, "missing");
    }
  } else {
    for (const auto& k : model_keys) {
      if (j.contains(k)) fail(k, "only with zone_model");
    }
  }
  for (const auto& k : keys) {
    if (!j.contains(k)) fail(k, "missing");
  }
  MonteCarloProtocol p;
  try {
    const std::string unit = j.at("budget_unit").get<std::string>();
    if (unit == "seconds") p.unit = BudgetUnit::kSeconds;
    else if (unit == "iterations") p.unit = BudgetUnit::kIterations;
    else fail("budget_unit", "must be \"seconds\" or \"iterations\"");
    // Whole numbers in range only: get<int> would turn 4.5 into 4 and 4294967300 into 4.
    const auto integer = [&](const Json& v, const std::string& field) -> int {
      if (!v.is_number_integer()) fail(field, "expected an integer");
      const bool fits = v.is_number_unsigned() ? v.get<std::uint64_t>() <= 1000000000ull
                                               : v.get<std::int64_t>() >= -1000000000ll && v.get<std::int64_t>() <= 1000000000ll;
      if (!fits) fail(field, "integer out of range");
      return v.get<int>();
    };
    if (!j.at("zones").is_array()) fail("zones", "expected an array of integers");
    for (std::size_t i = 0; i < j.at("zones").size(); ++i) p.zones.push_back(integer(j.at("zones")[i], "zones[" + std::to_string(i) + "]"));
    p.scenarios = integer(j.at("scenarios"), "scenarios");
    for (const auto& b : j.at("budgets")) {
      const std::string key = b.get<std::string>();
      p.budgets.push_back(parseOneBudget(key, p.unit, "budgets"));
    }
    p.planners = j.at("planners").get<std::vector<std::string>>();
    p.checkers = j.at("checkers").get<std::vector<std::string>>();
    if (!j.at("seed").is_number_unsigned()) fail("seed", "expected a non-negative integer");
    p.seed = j.at("seed").get<std::uint64_t>();
    p.filter_budget = parseOneBudget(j.at("filter_budget").get<std::string>(), p.unit, "filter_budget");
    p.filter_planner = j.at("filter_planner").get<std::string>();
    p.feasibility = Feasibility::kReference;  // files written before the key existed
    if (j.contains("feasibility")) {
      if (j.at("feasibility") != "any_solved") fail("feasibility", "must be \"any_solved\" (absent: the reference run decides)");
      p.feasibility = Feasibility::kAnySolved;
    }
    if (j.contains("threads")) {  // absent: [1] (files written before the key existed)
      if (!j.at("threads").is_array()) fail("threads", "expected an array of integers");
      p.threads.clear();
      for (std::size_t i = 0; i < j.at("threads").size(); ++i) {
        const std::string field = "threads[" + std::to_string(i) + "]";
        const int k = integer(j.at("threads")[i], field);
        if (k < 1) fail(field, "must be >= 1 (resolved thread count)");
        p.threads.push_back(static_cast<unsigned int>(k));
      }
      if (p.threads == std::vector<unsigned int>{1}) fail("threads", "[1] is written by leaving the key out");
    }
    if (!j.at("max_error").is_number()) fail("max_error", "expected a number");
    p.max_error = j.at("max_error").get<double>();
    if (j.contains("zone_model")) {
      p.zone_model = j.at("zone_model").get<std::string>();
      if (p.zone_model == "cardioid") fail("zone_model", "\"cardioid\" is written by leaving the model keys out");
      for (const char* k : {"pursuer_range", "speed_ratio", "capture_radius"}) {
        if (!j.at(k).is_number()) fail(k, "expected a number");
      }
      p.pursuer_range = j.at("pursuer_range").get<double>();
      p.speed_ratio = j.at("speed_ratio").get<double>();
      p.capture_radius = j.at("capture_radius").get<double>();
    }
  } catch (const Json::exception& e) {
    fail("(json)", std::string("wrong type: ") + e.what());
  } catch (const InputError& e) {
    fail(e.field(), e.reason());
  }
  try {
    validateProtocol(p);
  } catch (const InputError& e) {
    std::string field = e.field();
    if (field.rfind("--", 0) == 0) field = field.substr(2);
    std::replace(field.begin(), field.end(), '-', '_');
    fail(field, e.reason());
  }
  return p;
}

std::string protocolDifference(const MonteCarloProtocol& a, const MonteCarloProtocol& b) {
  const Json ja = Json::parse(protocolToJson(a));
  const Json jb = Json::parse(protocolToJson(b));
  for (const auto& [k, v] : ja.items()) {
    if (!jb.contains(k) || jb.at(k) != v) return k;
  }
  for (const auto& [k, v] : jb.items()) {  // keys written for one side only (the zone model's)
    (void)v;
    if (!ja.contains(k)) return k;
  }
  return "";
}

Shard parseShard(const std::string& text) {
  const auto slash = text.find('/');
  const auto bad = [&]() { return InputError("<argument>", "--shard", "expected i/n with 0 <= i < n, got '" + text + "'"); };
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) throw bad();
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  const auto digits = [](const std::string& s) { return !s.empty() && s.size() <= 9 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }); };
  if (!digits(a) || !digits(b)) throw bad();
  Shard s{std::stoi(a), std::stoi(b)};
  if (s.count < 1 || s.index >= s.count) throw bad();
  return s;
}

std::string shardToString(const Shard& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }

std::uint64_t scenarioSeed(std::uint64_t study_seed, int zones, int index) {
  return mix64(mix64(mix64(study_seed) ^ static_cast<std::uint64_t>(zones)) ^ static_cast<std::uint64_t>(index));
}

std::uint32_t plannerSeed(std::uint64_t scenario_seed) {
  // OMPL rejects seed 0; keep it in [1, 2^32 - 1].
  return static_cast<std::uint32_t>(mix64(scenario_seed) % 0xffffffffull) + 1u;
}

ScenarioRef scenarioRef(const MonteCarloProtocol& p, int zones, int index) {
  ScenarioRef r;
  r.zones = zones;
  r.index = index;
  r.scenario_seed = scenarioSeed(p.seed, zones, index);
  r.planner_seed = plannerSeed(r.scenario_seed);
  return r;
}

std::vector<ScenarioRef> studyScenarios(const MonteCarloProtocol& p, const Shard& shard) {
  std::vector<ScenarioRef> out;
  std::size_t position = 0;
  for (int n : p.zones) {
    for (int k = 0; k < p.scenarios; ++k, ++position) {
      if (position % static_cast<std::size_t>(shard.count) == static_cast<std::size_t>(shard.index)) {
        out.push_back(scenarioRef(p, n, k));
      }
    }
  }
  return out;
}

std::shared_ptr<const geometry::RangeModel> protocolZoneRange(const MonteCarloProtocol& p) {
  if (p.zone_model != "bez") return nullptr;
  return std::make_shared<const geometry::BezRange>(p.pursuer_range, p.speed_ratio, p.capture_radius);
}

geometry::Scenario makeScenario(const MonteCarloProtocol& protocol, const ScenarioRef& ref) {
  geometry::GeneratorOptions g;  // the paper's placement: σ = 0.2, R = 0.1, (0,0,0) → (1,1,0)
  g.zones = ref.zones;
  g.seed = ref.scenario_seed;
  g.range = protocolZoneRange(protocol);
  return geometry::generateScenario(g);
}

geometry::Scenario makeScenario(const ScenarioRef& ref) {
  geometry::GeneratorOptions g;  // the paper's defaults: r_max 0.15, σ = 0.2, R = 0.1, (0,0,0) → (1,1,0)
  g.zones = ref.zones;
  g.seed = ref.scenario_seed;
  return geometry::generateScenario(g);
}

std::string trialKeyString(const TrialKey& k) {
  return std::to_string(k.zones) + "/" + std::to_string(k.scenario) + "/" + k.planner + "/" + k.checker +
         (k.threads == 1 ? "" : "/t" + std::to_string(k.threads));
}

std::vector<TrialKey> studyTrials(const MonteCarloProtocol& p, const std::vector<ScenarioRef>& scenarios) {
  std::vector<TrialKey> out;
  for (const auto& s : scenarios) {
    for (const auto& pl : p.planners) {
      for (const auto& c : p.checkers) {
        for (unsigned int k : p.threads) out.push_back({s.zones, s.index, pl, c, k});
      }
    }
  }
  return out;
}

}  // namespace ezlift::study
