#include "ezlift/study/monte_carlo_records.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "ezlift/io/input_error.h"

namespace ezlift::study {

namespace {

std::string list(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

// The scenario checks shared by both kinds of line: in the protocol, in the shard, its seeds.
void checkScenario(const MonteCarloProtocol& p, const Shard& shard, int zones, int scenario, std::uint64_t scenario_seed,
                   std::uint32_t seed, const std::string& source) {
  const auto fail = [&](const std::string& field, const std::string& reason) { throw InputError(source, field, reason); };
  const auto n = std::find(p.zones.begin(), p.zones.end(), zones);
  if (n == p.zones.end()) {
    std::vector<std::string> z;
    for (int v : p.zones) z.push_back(std::to_string(v));
    fail("zones", std::to_string(zones) + " is not one of the protocol's zone counts (" + list(z) + ")");
  }
  if (scenario < 0 || scenario >= p.scenarios) {
    fail("scenario", std::to_string(scenario) + " is outside the protocol's scenarios 0.." + std::to_string(p.scenarios - 1));
  }
  const std::size_t position = static_cast<std::size_t>(n - p.zones.begin()) * static_cast<std::size_t>(p.scenarios) +
                               static_cast<std::size_t>(scenario);
  if (position % static_cast<std::size_t>(shard.count) != static_cast<std::size_t>(shard.index)) {
    fail("scenario", "scenario " + filterKeyString(zones, scenario) + " is outside the directory's shard " + shardToString(shard));
  }
  const std::uint64_t want = scenarioSeed(p.seed, zones, scenario);
  if (scenario_seed != want) {
    fail("scenario_seed", std::to_string(scenario_seed) + " is not scenario " + filterKeyString(zones, scenario) +
                              "'s seed under study seed " + std::to_string(p.seed) + " (" + std::to_string(want) + ")");
  }
  if (seed != plannerSeed(want)) {
    fail("seed", std::to_string(seed) + " is not the planner seed of scenario " + filterKeyString(zones, scenario) + " (" +
                     std::to_string(plannerSeed(want)) + ")");
  }
}

void checkLength(const std::optional<double>& v, const std::string& source, const std::string& field) {
  if (v && (!std::isfinite(*v) || *v < 0.0)) throw InputError(source, field, "expected null or a finite length >= 0");
}

void checkSeconds(double v, const std::string& source, const std::string& field) {
  if (!std::isfinite(v) || v < 0.0) throw InputError(source, field, "expected a finite number >= 0");
}

}  // namespace

void checkFilterRecord(const MonteCarloProtocol& p, const Shard& shard, const FilterRecord& r, const std::string& source) {
  const auto fail = [&](const std::string& field, const std::string& reason) { throw InputError(source, field, reason); };
  checkScenario(p, shard, r.zones, r.scenario, r.scenario_seed, r.seed, source);
  if (r.planner != p.filter_planner) fail("planner", "'" + r.planner + "' is not the protocol's reference planner '" + p.filter_planner + "'");
  if (r.budget != p.filter_budget.key) fail("budget", "'" + r.budget + "' is not the protocol's reference budget '" + p.filter_budget.key + "'");
  checkLength(r.length, source, "length");
  if (r.feasible && !r.length) fail("length", "a feasible verdict has the reference path's length");
  if (!r.feasible && r.length) fail("length", "an infeasible verdict has no length (null)");
  checkSeconds(r.planning_s, source, "planning_s");
}

void checkTrialRecord(const MonteCarloProtocol& p, const Shard& shard, const TrialRecord& r, const std::string& source,
                      const std::vector<std::size_t>& budget_indices) {
  const auto fail = [&](const std::string& field, const std::string& reason) { throw InputError(source, field, reason); };
  checkScenario(p, shard, r.key.zones, r.key.scenario, r.scenario_seed, r.seed, source);
  if (std::find(p.planners.begin(), p.planners.end(), r.key.planner) == p.planners.end()) {
    fail("planner", "'" + r.key.planner + "' is not one of the protocol's planners (" + list(p.planners) + ")");
  }
  if (std::find(p.checkers.begin(), p.checkers.end(), r.key.checker) == p.checkers.end()) {
    fail("checker", "'" + r.key.checker + "' is not one of the protocol's checkers (" + list(p.checkers) + ")");
  }
  if (std::find(p.threads.begin(), p.threads.end(), r.key.threads) == p.threads.end()) {
    std::string counts;
    for (unsigned int k : p.threads) counts += (counts.empty() ? "" : ", ") + std::to_string(k);
    fail("threads", std::to_string(r.key.threads) + " is not one of the protocol's thread counts (" + counts + ")");
  }
  const bool any_solved = p.feasibility == Feasibility::kAnySolved;
  if (any_solved && !r.planned) fail("planned", "must be true (feasibility any_solved plans every trial)");
  if (!any_solved && r.planned != r.feasible) fail("planned", "must equal feasible (only feasible scenarios are planned)");
  std::vector<std::string> keys;
  if (budget_indices.empty()) {
    for (const auto& b : p.budgets) keys.push_back(b.key);
  } else {
    for (std::size_t i : budget_indices) {
      if (i >= p.budgets.size()) throw std::invalid_argument("checkTrialRecord: budget index out of range");
      keys.push_back(p.budgets[i].key);
    }
  }
  std::set<std::string> seen;
  for (const auto& [key, o] : r.budgets) {
    const std::string f = "budgets." + key;
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) fail(f, "not a budget of the protocol (" + list(keys) + ")");
    if (!seen.insert(key).second) fail(f, "listed twice");
    if (o.solved != o.length.has_value()) fail(f, "a solved budget has a length, an unsolved one null");
    if (o.length && (!std::isfinite(*o.length) || *o.length < 0.0)) fail(f + ".length", "expected a finite length >= 0");
    if (o.solved && !r.feasible && !any_solved) fail(f + ".solved", "a trial of an infeasible scenario solves nothing");
    if (o.solved && !r.error.empty()) fail(f + ".solved", "a trial whose process failed (error) solves nothing");
  }
  for (const auto& k : keys) {
    if (!seen.count(k)) fail("budgets." + k, "missing (every budget of the protocol has an outcome)");
  }
  checkLength(r.first_solution_s, source, "first_solution_s");
  checkLength(r.reference_length, source, "reference_length");
  checkSeconds(r.planning_s, source, "planning_s");
  if (r.rejected_paths < 0) fail("rejected_paths", "expected an integer >= 0");
  if (r.runs < 0) fail("runs", "expected an integer >= 0");
}

StudyRecords parseStudyRecords(const MonteCarloProtocol& p, const Shard& shard, const std::vector<std::string>& filter_lines,
                               const std::string& filter_path, const std::vector<std::string>& trial_lines,
                               const std::string& trial_path) {
  StudyRecords out;
  std::map<std::string, std::pair<std::size_t, bool>> verdicts;  // N/k -> (line, feasible)
  for (std::size_t i = 0; i < filter_lines.size(); ++i) {
    const std::string source = filter_path + ": line " + std::to_string(i + 1);
    FilterRecord f = filterFromJsonLine(filter_lines[i], source);
    checkFilterRecord(p, shard, f, source);
    const std::string k = filterKeyString(f.zones, f.scenario);
    const auto [it, fresh] = verdicts.emplace(k, std::make_pair(i + 1, f.feasible));
    if (!fresh) {
      throw InputError(source, "(record)", "scenario " + k + " is also decided on line " + std::to_string(it->second.first) +
                                               " (a verdict is recorded once)");
    }
    out.filters.push_back(std::move(f));
  }
  std::map<std::string, std::size_t> trials;  // key -> line
  for (std::size_t i = 0; i < trial_lines.size(); ++i) {
    const std::string source = trial_path + ": line " + std::to_string(i + 1);
    TrialRecord t = trialFromJsonLine(trial_lines[i], source);
    checkTrialRecord(p, shard, t, source);
    const std::string k = trialKeyString(t.key);
    const auto [it, fresh] = trials.emplace(k, i + 1);
    if (!fresh) {
      throw InputError(source, "(record)", "trial " + k + " is also on line " + std::to_string(it->second) + " (a trial is recorded once)");
    }
    const std::string scenario = filterKeyString(t.key.zones, t.key.scenario);
    const auto v = verdicts.find(scenario);
    if (v == verdicts.end()) {
      throw InputError(source, "feasible", "scenario " + scenario + " has no verdict in " + filter_path +
                                               " (it is recorded before the scenario's trials)");
    }
    if (v->second.second != t.feasible) {
      throw InputError(source, "feasible", std::string(t.feasible ? "true" : "false") + ", but " + filter_path + " line " +
                                               std::to_string(v->second.first) + " decided scenario " + scenario + " " +
                                               (v->second.second ? "feasible" : "infeasible"));
    }
    out.trials.push_back(std::move(t));
  }
  return out;
}

}  // namespace ezlift::study
