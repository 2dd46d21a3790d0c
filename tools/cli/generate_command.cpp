#include <iostream>

#include "commands.h"
#include "zone_model_options.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/scenario_generator.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/io/text_file.h"

namespace ezlift::cli {

int runGenerate(const GenerateOptions& options) {
  if (options.zones < 0 || static_cast<std::size_t>(options.zones) > geometry::kMaxScenarioZones) {
    throw InputError("<argument>", "--zones",
                     "must be between 0 and " + std::to_string(geometry::kMaxScenarioZones));
  }
  if (options.output) (void)io::checkOutputFile(*options.output, "--output");  // before the work
  geometry::GeneratorOptions gen;
  gen.zones = options.zones;
  gen.seed = options.seed;
  gen.range = zoneRangeFromOptions(options.model, options.pursuer_range, options.speed_ratio, options.capture_radius);
  const geometry::Scenario scenario = geometry::generateScenario(gen);
  if (options.output) {
    geometry::saveScenario(scenario, *options.output);
    if (!options.quiet) {
      std::cerr << "ezlift generate: " << scenario.zones.size() << " zones (seed " << options.seed
                << ") -> " << *options.output << "\n";
    }
  } else {
    std::cout << geometry::scenarioToJson(scenario) << "\n";
  }
  return kExitOk;
}

}  // namespace ezlift::cli
