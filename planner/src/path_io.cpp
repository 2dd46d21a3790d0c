#include "ezlift/planner/path_io.h"

#include <cmath>
#include <limits>
#include <set>

#include <nlohmann/json.hpp>

#include "ezlift/geometry/dubins.h"
#include "ezlift/io/atomic_file.h"
#include "ezlift/io/input_error.h"
#include "ezlift/io/strict_json.h"
#include "ezlift/io/text_file.h"

namespace ezlift::planner {

using Json = nlohmann::json;
using geometry::LiftedState;
using geometry::Turn;

namespace {

Json stateJson(const LiftedState& s) { return Json::array({s.x, s.y, s.psi}); }

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    throw InputError(source_, field, reason);
  }
  double number(const Json& j, const std::string& field) const {
    if (!j.is_number()) fail(field, "expected a number, got " + std::string(j.type_name()));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(field, "not a finite number");
    return v;
  }
  std::uint64_t count(const Json& j, const std::string& field) const {
    if (!j.is_number_unsigned()) fail(field, "expected a non-negative integer");
    return j.get<std::uint64_t>();
  }
  std::string text(const Json& j, const std::string& field) const {
    if (!j.is_string()) fail(field, "expected a string, got " + std::string(j.type_name()));
    return j.get<std::string>();
  }
  LiftedState state(const Json& j, const std::string& field) const {
    if (!j.is_array() || j.size() != 3) fail(field, "expected [x, y, psi]");
    return {number(j[0], field + "[0]"), number(j[1], field + "[1]"), number(j[2], field + "[2]")};
  }
  void onlyKeys(const Json& j, const std::string& field, const std::set<std::string>& keys) const {
    if (!j.is_object()) fail(field.empty() ? "(root)" : field, "expected an object");
    for (const auto& [k, v] : j.items()) {
      (void)v;
      if (!keys.count(k)) fail(io::childKey(field, k), "unknown key");
    }
  }

 private:
  std::string source_;
};

}  // namespace

PathRecord makePathRecord(const PlanResult& result, const geometry::Scenario& scenario, const PlanOptions& options,
                          const RiskLevel& level) {
  PathRecord r;
  r.status = result.solved ? "solved" : "no_solution";
  if (result.solved) {
    r.path = result.path;
  } else {
    r.path.start = scenario.start;
    r.path.turn_radius = scenario.vehicle.turn_radius;
  }
  r.goal = scenario.goal;
  r.planner = result.planner;
  r.checker = result.checker;
  r.seed = options.seed;
  if (options.iterations) {
    r.iterations = options.iterations;
  } else {
    r.time_budget_s = options.time_budget_s;
  }
  r.first_solution_s = result.solved ? result.first_solution_s : std::nullopt;
  r.cost_history = result.cost_history;
  r.state_checks = result.state_checks;
  r.motion_checks = result.motion_checks;
  if (level.range_scale != 1.0) r.range_scale = level.range_scale;
  r.max_risk = level.max_risk;
  if (result.threads != 1) r.threads = result.threads;
  if (result.solved) {
    geometry::MarginOptions mo;
    mo.probe_scales = planningScales(scenario, level);
    // The pieces the planner validated (each from its exact start), as the re-check used them.
    r.risk = result.path_pieces.empty() ? geometry::computePathRisk(scenario, result.path, mo)
                                        : geometry::computePathRisk(scenario, result.path_pieces, mo);
  }
  return r;
}

PathRecord makeRiskLevelRecord(PlanResult& result, const geometry::Scenario& nominal, const PlanOptions& options,
                               const RiskLevel& level) {
  PathRecord record = makePathRecord(result, nominal, options, level);
  const auto& p = record.risk ? record.risk->engagement_probability : std::nullopt;
  if (result.solved && level.max_risk && p && !(*p <= *level.max_risk)) {
    result.solved = false;
    result.message = "the path's engagement probability " + Json(*p).dump() + " exceeds max_risk " +
                     Json(*level.max_risk).dump();
    record = makePathRecord(result, nominal, options, level);
  }
  return record;
}

namespace {
Json marginJson(double m) { return std::isfinite(m) ? Json(m) : Json(nullptr); }
}  // namespace

std::string pathRecordToJson(const PathRecord& r) {
  Json j;
  j["status"] = r.status;
  if (r.status == "solved") j["length"] = r.path.length(); else j["length"] = nullptr;
  j["start"] = stateJson(r.path.start);
  j["goal"] = Json::array({r.goal.position.x(), r.goal.position.y()});
  if (r.goal.heading) j["goal"].push_back(*r.goal.heading); else j["goal"].push_back(nullptr);
  j["turn_radius"] = r.path.turn_radius;
  j["segments"] = Json::array();
  for (const auto& s : r.path.segments) {
    j["segments"].push_back({{"turn", std::string(1, geometry::turnLetter(s.turn))}, {"length", s.length}});
  }
  j["waypoints"] = Json::array();
  j["waypoints"].push_back(stateJson(r.path.start));
  for (const auto& p : r.path.pieces()) j["waypoints"].push_back(stateJson(p.end()));
  j["planner"] = r.planner;
  j["checker"] = r.checker;
  j["seed"] = r.seed;
  if (r.time_budget_s) j["time_budget_s"] = *r.time_budget_s;
  if (r.iterations) j["iterations"] = *r.iterations;
  if (r.first_solution_s) j["first_solution_s"] = *r.first_solution_s; else j["first_solution_s"] = nullptr;
  j["cost_history"] = Json::array();
  for (const auto& c : r.cost_history) j["cost_history"].push_back(Json::array({c.time_s, c.length}));
  j["collision_checks"] = {{"states", r.state_checks}, {"motions", r.motion_checks}};
  if (r.risk) {
    Json risk;
    risk["margin"] = marginJson(r.risk->margin);
    risk["zone_margins"] = Json::array();
    for (const double m : r.risk->zone_margins) risk["zone_margins"].push_back(marginJson(m));
    if (r.risk->engagement_probability) risk["engagement_probability"] = *r.risk->engagement_probability;
    j["risk"] = risk;
  }
  if (r.range_scale) j["range_scale"] = *r.range_scale;
  if (r.max_risk) j["max_risk"] = *r.max_risk;
  if (r.threads) j["threads"] = *r.threads;
  return j.dump(1) + "\n";
}

PathRecord parsePathRecord(const std::string& text, const std::string& source) {
  const Reader rd(source);
  // Strict: a duplicate key (which nlohmann would silently resolve to the last one), a number
  // beyond a double (found by fuzzing) or a syntax error is one line naming the field.
  const Json j = io::parseStrictJson(text, source);
  rd.onlyKeys(j, "", {"status", "length", "start", "goal", "turn_radius", "segments", "waypoints", "planner", "checker",
                      "seed", "time_budget_s", "iterations", "first_solution_s", "cost_history", "collision_checks",
                      "risk", "range_scale", "max_risk", "threads"});
  for (const char* key : {"status", "start", "turn_radius", "segments"}) {
    if (!j.contains(key)) rd.fail(key, "missing");
  }
  PathRecord r;
  r.status = rd.text(j["status"], "status");
  if (r.status != "solved" && r.status != "no_solution") rd.fail("status", "must be \"solved\" or \"no_solution\"");
  r.path.start = rd.state(j["start"], "start");
  r.path.turn_radius = rd.number(j["turn_radius"], "turn_radius");
  if (!(r.path.turn_radius >= geometry::kMinDubinsTurnRadius && r.path.turn_radius <= geometry::kMaxDubinsTurnRadius)) {
    rd.fail("turn_radius", "must be in [2.2e-308, 1.1e307] (1/R and 2πR finite)");
  }
  const Json& segs = j["segments"];
  if (!segs.is_array()) rd.fail("segments", "expected an array");
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string f = "segments[" + std::to_string(i) + "]";
    rd.onlyKeys(segs[i], f, {"turn", "length"});
    if (!segs[i].contains("turn") || !segs[i].contains("length")) rd.fail(f, "needs \"turn\" and \"length\"");
    const std::string t = rd.text(segs[i]["turn"], f + ".turn");
    const double len = rd.number(segs[i]["length"], f + ".length");
    if (len < 0.0) rd.fail(f + ".length", "must be >= 0");
    Turn turn;
    if (t == "L") turn = Turn::Left;
    else if (t == "S") turn = Turn::Straight;
    else if (t == "R") turn = Turn::Right;
    else rd.fail(f + ".turn", "must be \"L\", \"S\" or \"R\"");
    r.path.segments.push_back({turn, len});
  }
  if (j.contains("goal")) {
    const Json& g = j["goal"];
    if (!g.is_array() || g.size() != 3) rd.fail("goal", "expected [x, y, psi or null]");
    r.goal.position = {rd.number(g[0], "goal[0]"), rd.number(g[1], "goal[1]")};
    r.goal_stated = true;
    if (g[2].is_null()) r.goal.heading.reset(); else r.goal.heading = rd.number(g[2], "goal[2]");
  }
  if (j.contains("planner")) r.planner = rd.text(j["planner"], "planner");
  if (j.contains("checker")) r.checker = rd.text(j["checker"], "checker");
  if (j.contains("seed")) r.seed = rd.count(j["seed"], "seed");
  if (j.contains("time_budget_s")) r.time_budget_s = rd.number(j["time_budget_s"], "time_budget_s");
  if (j.contains("iterations")) r.iterations = rd.count(j["iterations"], "iterations");
  if (j.contains("threads")) {
    r.threads = rd.count(j["threads"], "threads");
    if (*r.threads < 2 || *r.threads > kMaxPlanThreads) {
      rd.fail("threads", "must be in [2, " + std::to_string(kMaxPlanThreads) + "] (a one-search plan states none)");
    }
  }
  if (j.contains("first_solution_s") && !j["first_solution_s"].is_null()) {
    r.first_solution_s = rd.number(j["first_solution_s"], "first_solution_s");
  }
  if (j.contains("length") && !j["length"].is_null()) r.stated_length = rd.number(j["length"], "length");
  if (j.contains("waypoints")) {
    const Json& w = j["waypoints"];
    if (!w.is_array()) rd.fail("waypoints", "expected an array");
    r.stated_waypoints.emplace();
    r.stated_waypoints->reserve(w.size());
    for (std::size_t i = 0; i < w.size(); ++i) r.stated_waypoints->push_back(rd.state(w[i], "waypoints[" + std::to_string(i) + "]"));
  }
  if (j.contains("cost_history")) {
    const Json& h = j["cost_history"];
    if (!h.is_array()) rd.fail("cost_history", "expected an array");
    for (std::size_t i = 0; i < h.size(); ++i) {
      const std::string f = "cost_history[" + std::to_string(i) + "]";
      if (!h[i].is_array() || h[i].size() != 2) rd.fail(f, "expected [time_s, length]");
      r.cost_history.push_back({rd.number(h[i][0], f + "[0]"), rd.number(h[i][1], f + "[1]")});
    }
  }
  if (j.contains("collision_checks")) {
    const Json& c = j["collision_checks"];
    rd.onlyKeys(c, "collision_checks", {"states", "motions"});
    if (c.contains("states")) r.state_checks = rd.count(c["states"], "collision_checks.states");
    if (c.contains("motions")) r.motion_checks = rd.count(c["motions"], "collision_checks.motions");
  }
  if (j.contains("risk")) {
    const Json& k = j["risk"];
    rd.onlyKeys(k, "risk", {"margin", "zone_margins", "engagement_probability"});
    if (!k.contains("margin") || !k.contains("zone_margins")) rd.fail("risk", "needs \"margin\" and \"zone_margins\"");
    auto margin = [&](const Json& v, const std::string& f) {
      if (v.is_null()) return std::numeric_limits<double>::infinity();
      const double m = rd.number(v, f);
      if (m < 0.0) rd.fail(f, "must be >= 0 or null (+infinity)");
      return m;
    };
    geometry::PathRisk risk;
    risk.margin = margin(k["margin"], "risk.margin");
    const Json& zm = k["zone_margins"];
    if (!zm.is_array()) rd.fail("risk.zone_margins", "expected an array");
    for (std::size_t i = 0; i < zm.size(); ++i) {
      risk.zone_margins.push_back(margin(zm[i], "risk.zone_margins[" + std::to_string(i) + "]"));
    }
    if (k.contains("engagement_probability")) {
      const double p = rd.number(k["engagement_probability"], "risk.engagement_probability");
      if (!(p >= 0.0 && p <= 1.0)) rd.fail("risk.engagement_probability", "must be in [0, 1]");
      risk.engagement_probability = p;
    }
    r.risk = risk;
  }
  if (j.contains("range_scale")) {
    r.range_scale = rd.number(j["range_scale"], "range_scale");
    if (!(*r.range_scale > 0.0)) rd.fail("range_scale", "must be > 0");
  }
  if (j.contains("max_risk")) {
    r.max_risk = rd.number(j["max_risk"], "max_risk");
    if (!(*r.max_risk > 0.0 && *r.max_risk < 1.0)) rd.fail("max_risk", "must be in (0, 1)");
  }
  return r;
}

PathRecord loadPathRecord(const std::string& path) {
  return parsePathRecord(io::readTextFile(path), path);
}

void savePathRecord(const PathRecord& record, const std::string& path) {
  io::writeFileAtomically(path, pathRecordToJson(record));
}

}  // namespace ezlift::planner
