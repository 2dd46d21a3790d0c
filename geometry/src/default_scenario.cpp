#include "ezlift/geometry/default_scenario.h"

#include "ezlift/geometry/scenario_generator.h"
#include "ezlift/geometry/scenario_io.h"

namespace ezlift::geometry {

Scenario defaultScenario() {
  GeneratorOptions options;  // the paper's domain, vehicle, start, goal, N = 16, r_max = 0.15
  options.seed = kDefaultScenarioSeed;
  return generateScenario(options);
}

std::string defaultScenarioJson() {
  static const std::string json = scenarioToJson(defaultScenario());
  return json;
}

}  // namespace ezlift::geometry
