// Uses ezlift as a library: analytic and mesh checks and a short plan on the default scenario.
#include <iostream>

#include <ezlift/compare/query_sampling.h>
#include <ezlift/geometry/analytic_checker.h>
#include <ezlift/geometry/default_scenario.h>
#include <ezlift/meshes/mesh_world.h>
#include <ezlift/planner/plan.h>

int main() {
  const auto scenario = ezlift::geometry::defaultScenario();
  const ezlift::geometry::AnalyticChecker analytic(scenario.zones, scenario.domain);
  const ezlift::meshes::MeshWorld mesh(scenario.zones, scenario.domain);
  if (!analytic.checkState(scenario.start).free || !mesh.checkState(scenario.start).free) return 1;
  if (ezlift::compare::sampleStates(scenario.domain, 10, 1).size() != 10) return 1;
  ezlift::planner::PlanOptions options;
  options.time_budget_s = 0.3;
  const auto result = ezlift::planner::planPath(scenario, analytic, options);
  std::cout << "consumer: " << (result.solved ? "solved" : "no solution") << ", length " << result.length << "\n";
  return result.solved ? 0 : 1;
}
