// Uses ezlift as a library: analytic and mesh checks, a short plan on the default scenario, and
// a Monte Carlo study's trial list (ezlift::study).
#include <iostream>

#include <ezlift/compare/query_sampling.h>
#include <ezlift/geometry/analytic_checker.h>
#include <ezlift/geometry/default_scenario.h>
#include <ezlift/meshes/mesh_world.h>
#include <ezlift/planner/plan.h>
#include <ezlift/study/monte_carlo_protocol.h>

int main() {
  const auto scenario = ezlift::geometry::defaultScenario();
  const ezlift::geometry::AnalyticChecker analytic(scenario.zones, scenario.domain);
  const ezlift::meshes::MeshWorld mesh(scenario.zones, scenario.domain);
  if (!analytic.checkState(scenario.start).free || !mesh.checkState(scenario.start).free) return 1;
  if (ezlift::compare::sampleStates(scenario.domain, 10, 1).size() != 10) return 1;
  ezlift::study::MonteCarloProtocol protocol;
  protocol.zones = {4};
  protocol.scenarios = 2;
  protocol.planners = {"rrtstar"};
  protocol.checkers = {"analytic"};
  if (ezlift::study::studyTrials(protocol, ezlift::study::studyScenarios(protocol, ezlift::study::parseShard("0/1"))).size() != 2) {
    return 1;
  }
  ezlift::planner::PlanOptions options;
  options.time_budget_s = 0.3;
  const auto result = ezlift::planner::planPath(scenario, analytic, options);
  std::cout << "consumer: " << (result.solved ? "solved" : "no solution") << ", length " << result.length << "\n";
  return result.solved ? 0 : 1;
}
