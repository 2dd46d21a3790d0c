#pragma once
// Hand-built Monte Carlo records for the study tests (test_monte_carlo) and the trial-records
// fuzz target: one way to build a filter record (a scenario's reference verdict) that the
// protocol's checks accept (study/monte_carlo_records.h). No GoogleTest here (the fuzz target
// has none).
#include <optional>

#include "ezlift/study/monte_carlo_protocol.h"
#include "ezlift/study/monte_carlo_trial.h"

namespace ezlift::study_test {

/// The reference verdict on scenario `scenario` of `zones` zones under `protocol`: that
/// scenario's seeds (scenarioRef), the protocol's reference planner and budget, `feasible`,
/// `length` (LU; the protocol's checks want one iff feasible) and `planning_s` (s).
inline study::FilterRecord filterRecord(const study::MonteCarloProtocol& protocol, int zones, int scenario, bool feasible,
                                        std::optional<double> length = std::nullopt, double planning_s = 0.0) {
  const study::ScenarioRef s = study::scenarioRef(protocol, zones, scenario);
  study::FilterRecord f;
  f.zones = zones;
  f.scenario = scenario;
  f.scenario_seed = s.scenario_seed;
  f.seed = s.planner_seed;
  f.feasible = feasible;
  f.length = length;
  f.planning_s = planning_s;
  f.planner = protocol.filter_planner;
  f.budget = protocol.filter_budget.key;
  return f;
}

}  // namespace ezlift::study_test
