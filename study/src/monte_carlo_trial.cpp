#include "ezlift/study/monte_carlo_trial.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <nlohmann/json.hpp>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/checker_kind.h"
#include "ezlift/io/input_error.h"
#include "ezlift/io/strict_json.h"
#include "ezlift/meshes/checker_factory.h"

namespace ezlift::study {

using Json = nlohmann::json;

namespace {

Json optionalNumber(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

class LineReader {
 public:
  LineReader(const std::string& line, std::string source) : source_(std::move(source)) {
    j_ = io::parseStrictJson(line, source_);  // duplicate keys, 1e400, trailing text: errors
    if (!j_.is_object()) fail("(root)", "expected an object");
  }
  [[noreturn]] void fail(const std::string& field, const std::string& reason) const { throw InputError(source_, field, reason); }
  const Json& at(const std::string& k) const {
    if (!j_.contains(k)) fail(k, "missing");
    return j_.at(k);
  }
  const Json& root() const { return j_; }
  int integer(const std::string& k) const {
    const Json& v = at(k);
    if (!v.is_number_integer()) fail(k, "expected an integer");
    // Range first: get<int> would wrap 4294967300 to 4.
    if (v.is_number_unsigned() ? v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<int>::max())
                               : (v.get<std::int64_t>() < std::numeric_limits<int>::min() ||
                                  v.get<std::int64_t>() > std::numeric_limits<int>::max())) {
      fail(k, "integer out of range");
    }
    return v.get<int>();
  }
  std::uint32_t seed(const std::string& k) const {
    const std::uint64_t v = count(k);
    if (v > std::numeric_limits<std::uint32_t>::max()) fail(k, "an OMPL seed is at most 4294967295");
    return static_cast<std::uint32_t>(v);
  }
  std::uint64_t count(const std::string& k) const {
    const Json& v = at(k);
    if (!v.is_number_unsigned()) fail(k, "expected a non-negative integer");
    return v.get<std::uint64_t>();
  }
  bool flag(const std::string& k) const {
    const Json& v = at(k);
    if (!v.is_boolean()) fail(k, "expected true or false");
    return v.get<bool>();
  }
  double number(const Json& v, const std::string& field) const {
    if (!v.is_number() || !std::isfinite(v.get<double>())) fail(field, "expected a finite number");
    return v.get<double>();
  }
  double number(const std::string& k) const { return number(at(k), k); }
  std::optional<double> optionalNumber(const std::string& k) const {
    const Json& v = at(k);
    if (v.is_null()) return std::nullopt;
    return number(v, k);
  }
  std::string text(const std::string& k) const {
    const Json& v = at(k);
    if (!v.is_string()) fail(k, "expected a string");
    return v.get<std::string>();
  }

 private:
  std::string source_;
  Json j_;
};

}  // namespace

std::string filterKeyString(int zones, int scenario) { return std::to_string(zones) + "/" + std::to_string(scenario); }

std::string trialToJsonLine(const TrialRecord& r) {
  Json j;
  j["zones"] = r.key.zones;
  j["scenario"] = r.key.scenario;
  j["scenario_seed"] = r.scenario_seed;
  j["seed"] = r.seed;
  j["planner"] = r.key.planner;
  j["checker"] = r.key.checker;
  if (r.key.threads != 1) j["threads"] = r.key.threads;  // absent: 1 (older records unchanged)
  j["feasible"] = r.feasible;
  j["planned"] = r.planned;
  Json b = Json::object();
  for (const auto& [key, o] : r.budgets) b[key] = {{"solved", o.solved}, {"length", optionalNumber(o.length)}};
  j["budgets"] = b;
  j["first_solution_s"] = optionalNumber(r.first_solution_s);
  j["first_solution_iterations"] = r.first_solution_iterations ? Json(*r.first_solution_iterations) : Json(nullptr);
  j["checks"] = r.checks;
  j["verified"] = r.verified;
  j["rejected_paths"] = r.rejected_paths;
  j["planning_s"] = r.planning_s;
  j["runs"] = r.runs;
  j["reference_length"] = optionalNumber(r.reference_length);
  j["message"] = r.message;
  j["error"] = r.error;
  return j.dump();
}

TrialRecord trialFromJsonLine(const std::string& line, const std::string& source) {
  const LineReader rd(line, source);
  TrialRecord r;
  r.key.zones = rd.integer("zones");
  r.key.scenario = rd.integer("scenario");
  r.key.planner = rd.text("planner");
  r.key.checker = rd.text("checker");
  if (rd.root().contains("threads")) {  // absent: 1 (records written before the field existed)
    const int k = rd.integer("threads");
    if (k < 2 || k > static_cast<int>(planner::kMaxPlanThreads)) {
      rd.fail("threads", "must be in [2, " + std::to_string(planner::kMaxPlanThreads) + "] (1 is written by leaving it out)");
    }
    r.key.threads = static_cast<unsigned int>(k);
  }
  r.scenario_seed = rd.count("scenario_seed");
  r.seed = rd.seed("seed");
  r.feasible = rd.flag("feasible");
  r.planned = rd.flag("planned");
  const Json& b = rd.at("budgets");
  if (!b.is_object()) rd.fail("budgets", "expected an object");
  for (const auto& [key, o] : b.items()) {
    const std::string f = "budgets." + key;
    if (!o.is_object() || !o.contains("solved") || !o.contains("length") || !o.at("solved").is_boolean()) {
      rd.fail(f, "expected {\"solved\": bool, \"length\": number|null}");
    }
    BudgetOutcome out;
    out.solved = o.at("solved").get<bool>();
    if (!o.at("length").is_null()) out.length = rd.number(o.at("length"), f + ".length");
    if (out.solved != out.length.has_value()) rd.fail(f, "a solved budget has a length, an unsolved one null");
    r.budgets.emplace_back(key, out);
  }
  r.first_solution_s = rd.optionalNumber("first_solution_s");
  if (!rd.at("first_solution_iterations").is_null()) r.first_solution_iterations = rd.count("first_solution_iterations");
  r.checks = rd.count("checks");
  r.verified = rd.flag("verified");
  r.rejected_paths = rd.integer("rejected_paths");
  r.planning_s = rd.number("planning_s");
  r.runs = rd.integer("runs");
  r.reference_length = rd.optionalNumber("reference_length");
  r.message = rd.text("message");
  r.error = rd.text("error");
  return r;
}

std::string filterToJsonLine(const FilterRecord& r) {
  Json j;
  j["zones"] = r.zones;
  j["scenario"] = r.scenario;
  j["scenario_seed"] = r.scenario_seed;
  j["seed"] = r.seed;
  j["feasible"] = r.feasible;
  j["length"] = optionalNumber(r.length);
  j["planning_s"] = r.planning_s;
  j["planner"] = r.planner;
  j["budget"] = r.budget;
  j["error"] = r.error;
  return j.dump();
}

FilterRecord filterFromJsonLine(const std::string& line, const std::string& source) {
  const LineReader rd(line, source);
  FilterRecord r;
  r.zones = rd.integer("zones");
  r.scenario = rd.integer("scenario");
  r.scenario_seed = rd.count("scenario_seed");
  r.seed = rd.seed("seed");
  r.feasible = rd.flag("feasible");
  r.length = rd.optionalNumber("length");
  r.planning_s = rd.number("planning_s");
  r.planner = rd.text("planner");
  r.budget = rd.text("budget");
  r.error = rd.text("error");
  return r;
}

std::vector<BudgetOutcome> bestAcceptedByBudget(const planner::PlanResult& result, const geometry::Scenario& scenario,
                                                const geometry::CollisionChecker& checker,
                                                const std::vector<Budget>& budgets, BudgetUnit unit, double run_budget,
                                                int* rejected) {
  struct Candidate {
    double at;  // seconds or iterations at which it was reported
    const planner::PlannedPath* path;
    int accepted;  // -1 unknown, 0 no, 1 yes
  };
  const auto when = [&](const planner::CostSample& c) { return unit == BudgetUnit::kSeconds ? c.time_s : static_cast<double>(c.iteration); };
  std::vector<Candidate> candidates;
  const std::size_t n = std::min(result.cost_history.size(), result.intermediate_paths.size());
  for (std::size_t i = 0; i < n; ++i) candidates.push_back({when(result.cost_history[i]), &result.intermediate_paths[i], -1});
  const planner::PlannedPath final_path{result.path, result.path_pieces};
  if (!result.path.segments.empty() && !result.cost_history.empty()) {
    // The final path: found when its cost was last reported (planPath appends it otherwise).
    candidates.push_back({when(result.cost_history.back()), &final_path, result.solved ? 1 : 0});
  } else if (!result.path.segments.empty()) {
    candidates.push_back({unit == BudgetUnit::kSeconds ? result.planning_s : static_cast<double>(result.iterations),
                          &final_path, result.solved ? 1 : 0});
  }
  int rejected_count = result.solved || result.path.segments.empty() ? 0 : 1;
  std::vector<BudgetOutcome> out;
  for (const auto& b : budgets) {
    BudgetOutcome o;
    if (b.value <= run_budget) {
      const bool whole_run = b.value == run_budget;  // the run's own budget: everything it found
      for (std::size_t i = candidates.size(); i-- > 0;) {
        Candidate& c = candidates[i];
        if (!whole_run && c.at > b.value) continue;
        if (c.accepted < 0) {
          c.accepted = planner::checkPlannedPath(*c.path, scenario, checker).empty() ? 1 : 0;
          if (!c.accepted) ++rejected_count;
        }
        if (c.accepted) {
          const double len = c.path->controls.length();
          if (!o.length || len < *o.length) o.length = len;
          break;  // improving solutions: the newest accepted one is the best
        }
      }
      o.solved = o.length.has_value();
    }
    out.push_back(o);
  }
  if (rejected) *rejected = rejected_count;
  return out;
}

planner::PlanOptions studyPlanOptions(const MonteCarloProtocol& protocol, const PlannerVariant& variant, double budget,
                             std::uint32_t seed, unsigned int threads) {
  planner::PlanOptions o;
  o.planner = variant.name;
  o.params = variant.params;
  o.threads = threads;
  o.motion_validation = variant.validation;
  o.seed = seed;
  o.keep_intermediate_paths = true;
  if (protocol.unit == BudgetUnit::kIterations) {
    o.iterations = static_cast<std::uint64_t>(budget);
  } else {
    o.time_budget_s = budget;
  }
  return o;
}

FilterRecord runFilter(const MonteCarloProtocol& protocol, const ScenarioRef& ref) {
  const geometry::Scenario scenario = makeScenario(protocol, ref);
  const geometry::AnalyticChecker checker(scenario.zones, scenario.domain);
  planner::PlanOptions o = studyPlanOptions(protocol, parsePlannerVariant(protocol.filter_planner, "filter_planner"),
                                   protocol.filter_budget.value, ref.planner_seed);
  o.keep_intermediate_paths = false;
  o.stop_at_first_solution = true;  // feasibility only: a solution within the budget
  FilterRecord r;
  r.zones = ref.zones;
  r.scenario = ref.index;
  r.scenario_seed = ref.scenario_seed;
  r.seed = ref.planner_seed;
  r.planner = protocol.filter_planner;
  r.budget = protocol.filter_budget.key;
  try {
    const planner::PlanResult p = planner::planPath(scenario, checker, o);
    r.feasible = p.solved;
    if (p.solved) r.length = p.length;
    r.planning_s = p.planning_s;
  } catch (const InputError& e) {
    // Endpoints inside a zone: no path exists (the generator rejects this; kept for safety).
    r.feasible = false;
    r.error = e.what();
  }
  return r;
}

TrialRecord runTrial(const MonteCarloProtocol& protocol, const TrialKey& key, const std::vector<std::size_t>& budget_indices) {
  const ScenarioRef ref = scenarioRef(protocol, key.zones, key.scenario);
  const geometry::Scenario scenario = makeScenario(protocol, ref);
  const std::unique_ptr<geometry::CollisionChecker> checker =
      meshes::makeChecker(geometry::parseCheckerKind(key.checker, "<trial>", "checker"), scenario.zones, scenario.domain,
                          meshes::MeshWorldOptions{protocol.max_error}, "<scenario " + filterKeyString(ref.zones, ref.index) + ">");
  std::vector<Budget> budgets;
  if (budget_indices.empty()) {
    budgets = protocol.budgets;
  } else {
    for (std::size_t i : budget_indices) budgets.push_back(protocol.budgets.at(i));
  }
  double run_budget = 0.0;
  for (const auto& b : budgets) run_budget = std::max(run_budget, b.value);

  TrialRecord r;
  r.key = key;
  r.scenario_seed = ref.scenario_seed;
  r.seed = ref.planner_seed;
  r.runs = 1;
  const planner::PlanResult p = planner::planPath(scenario, *checker, studyPlanOptions(protocol, parsePlannerVariant(key.planner), run_budget, ref.planner_seed, key.threads));
  const std::vector<BudgetOutcome> outcomes =
      bestAcceptedByBudget(p, scenario, *checker, budgets, protocol.unit, run_budget, &r.rejected_paths);
  for (std::size_t i = 0; i < budgets.size(); ++i) r.budgets.emplace_back(budgets[i].key, outcomes[i]);
  r.first_solution_s = p.first_solution_s;
  if (!p.cost_history.empty()) r.first_solution_iterations = p.cost_history.front().iteration;
  r.checks = p.state_checks + p.motion_checks + p.piece_checks;
  r.verified = p.solved;
  r.planning_s = p.planning_s;
  r.message = p.message;
  return r;
}

TrialRecord infeasibleTrial(const MonteCarloProtocol& protocol, const TrialKey& key) {
  const ScenarioRef ref = scenarioRef(protocol, key.zones, key.scenario);
  TrialRecord r;
  r.key = key;
  r.scenario_seed = ref.scenario_seed;
  r.seed = ref.planner_seed;
  r.feasible = false;
  r.planned = false;
  for (const auto& b : protocol.budgets) r.budgets.emplace_back(b.key, BudgetOutcome{});
  r.message = "infeasible: the reference run found no path";
  return r;
}

TrialRecord failedTrial(const MonteCarloProtocol& protocol, const TrialKey& key, const std::string& error) {
  TrialRecord r = infeasibleTrial(protocol, key);
  r.feasible = true;
  r.planned = true;
  r.message.clear();
  r.error = error;
  return r;
}

TrialRecord combineRuns(const MonteCarloProtocol& protocol, const std::vector<TrialRecord>& runs) {
  if (runs.empty()) throw std::invalid_argument("combineRuns: no runs");
  TrialRecord r = runs.front();
  r.budgets.clear();
  r.checks = 0;
  r.planning_s = 0.0;
  r.rejected_paths = 0;
  r.runs = 0;
  double largest = -1.0;
  for (const auto& b : protocol.budgets) {
    BudgetOutcome o;
    for (const auto& run : runs) {
      for (const auto& [key, outcome] : run.budgets) {
        if (key == b.key) o = outcome;
      }
    }
    r.budgets.emplace_back(b.key, o);
  }
  for (const auto& run : runs) {
    r.checks += run.checks;
    r.planning_s += run.planning_s;
    r.rejected_paths += run.rejected_paths;
    r.runs += run.runs;
    if (!run.error.empty() && r.error.empty()) r.error = run.error;
    double run_max = 0.0;
    for (const auto& [key, outcome] : run.budgets) {
      (void)outcome;
      for (const auto& b : protocol.budgets) {
        if (b.key == key) run_max = std::max(run_max, b.value);
      }
    }
    if (run_max > largest) {
      largest = run_max;
      r.first_solution_s = run.first_solution_s;
      r.first_solution_iterations = run.first_solution_iterations;
      r.verified = run.verified;
      r.message = run.message;
    }
  }
  return r;
}

}  // namespace ezlift::study
