// Fuzz target: planner parameters (`ezlift plan --param name=value`) through makePlanner and a
// short planPath run. Input: a planner byte, a scenario byte (the default scenario, a free goal
// heading, no zones), then assignments, each a byte choosing one of the planner's declared
// parameters followed by its value up to a NUL byte (any bytes).
// Properties: makePlanner/planPath either throw InputError with a one-line message naming
// "--param" (makePlanner) or "PlanOptions::params" (planPath), or plan within the 100-iteration budget (libFuzzer's -timeout and -rss_limit_mb
// catch a parameter that makes a planner ignore its budget or allocate without bound), and a
// solved path passes the independent verifier.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/util/Console.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/planner/plan.h"
#include "ezlift/planner/planner_factory.h"
#include "ezlift/planner/robust_dubins_state_space.h"
#include "fuzz_check.h"

using namespace ezlift;

namespace {

// Each planner's declared parameter names (from a planner made on a small space).
const std::map<std::string, std::vector<std::string>>& declaredParams() {
  static const auto names = [] {
    auto space = std::make_shared<planner::RobustDubinsStateSpace>(0.1);
    ompl::base::RealVectorBounds bounds(2);
    bounds.setLow(0.0);
    bounds.setHigh(1.0);
    space->setBounds(bounds);
    auto si = std::make_shared<ompl::base::SpaceInformation>(space);
    si->setStateValidityChecker([](const ompl::base::State*) { return true; });
    si->setup();
    std::map<std::string, std::vector<std::string>> out;
    for (const auto& name : planner::plannerNames()) {
      planner::makePlanner(name, si)->params().getParamNames(out[name]);
    }
    return out;
  }();
  return names;
}

std::vector<geometry::Scenario> scenarios() {
  geometry::Scenario free_heading = geometry::defaultScenario();
  free_heading.goal.heading.reset();
  geometry::Scenario open = geometry::defaultScenario();
  open.zones.clear();
  return {geometry::defaultScenario(), free_heading, open};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool quiet = (ompl::msg::setLogLevel(ompl::msg::LOG_NONE), true);
  (void)quiet;
  static const std::vector<geometry::Scenario> all = scenarios();
  if (size < 2) return 0;
  const auto& names = planner::plannerNames();
  planner::PlanOptions options;
  options.planner = names[data[0] % names.size()];
  const geometry::Scenario& scenario = all[data[1] % all.size()];
  const std::vector<std::string>& declared = declaredParams().at(options.planner);
  for (std::size_t i = 2; i < size && !declared.empty();) {
    const std::string& key = declared[data[i++] % declared.size()];
    std::string value;
    while (i < size && data[i] != 0) value += static_cast<char>(data[i++]);
    ++i;  // the NUL
    options.params.emplace_back(key, value);
    if (options.params.size() >= 8) break;
  }
  options.iterations = 100;
  options.seed = 1;
  const geometry::AnalyticChecker checker(scenario.zones, scenario.domain);
  planner::PlanResult result;
  try {
    result = planner::planPath(scenario, checker, options);
  } catch (const InputError& e) {
    const std::string what = e.what();
    FUZZ_CHECK(what.find('\n') == std::string::npos, "multi-line error: %s", what.c_str());
    FUZZ_CHECK(e.field() == "PlanOptions::params", "error does not name PlanOptions::params: %s", what.c_str());
    return 0;
  }
  if (result.solved) {
    FUZZ_CHECK(geometry::verifyPath(result.path, scenario).valid, "%s: a solved path fails verification",
               options.planner.c_str());
  }
  return 0;
}
