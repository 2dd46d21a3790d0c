// Fuzz target: the scenario parser and validator (geometry/scenario_io.h).
// Properties: parseScenario either throws InputError with a one-line message naming the source,
// or returns a scenario that passes validateScenario, serialises, and reads back to the same
// text; the analytic checker and the planner's endpoint check accept any parsed scenario
// (no crash, no exception other than InputError).
#include <cstdint>
#include <string>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/planner/plan.h"
#include "fuzz_check.h"

using namespace ezlift;

namespace {

void checkMessage(const InputError& e, const std::string& source) {
  const std::string what = e.what();
  FUZZ_CHECK(what.find('\n') == std::string::npos, "multi-line error: %s", what.c_str());
  FUZZ_CHECK(what.rfind(source + ": ", 0) == 0, "error does not name the source: %s", what.c_str());
  FUZZ_CHECK(!e.field().empty() && !e.reason().empty(), "empty field or reason: %s", what.c_str());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  geometry::Scenario scenario;
  try {
    scenario = geometry::parseScenario(text, "<fuzz>");
  } catch (const InputError& e) {
    checkMessage(e, "<fuzz>");
    return 0;
  }
  geometry::validateScenario(scenario, "<fuzz>");  // must not throw for a parsed scenario
  const std::string json = geometry::scenarioToJson(scenario);
  const geometry::Scenario again = geometry::parseScenario(json, "<round trip>");
  FUZZ_CHECK(geometry::scenarioToJson(again) == json, "round trip changed the scenario:\n%s", json.c_str());

  if (scenario.zones.size() <= 256) {
    const geometry::AnalyticChecker checker(scenario.zones, scenario.domain);
    (void)checker.checkState(scenario.start);
    (void)checker.checkState(scenario.goal.state());
    try {
      planner::requireFreeEndpoints(scenario, "<fuzz>");
    } catch (const InputError& e) {
      checkMessage(e, "<fuzz>");
    }
  }
  return 0;
}
