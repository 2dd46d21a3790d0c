// Cost of the risk block (path_risk.h): certified margins of a planned path to every zone, at
// N = 24 (unit square) and N = 1000 (the domain scaled to keep N = 24's density).
//   build/bin/bench_risk
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include <benchmark/benchmark.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/path_risk.h"
#include "ezlift/geometry/scenario_generator.h"
#include "ezlift/planner/plan.h"
#include <ompl/util/Console.h>

using namespace ezlift;

namespace {

struct Fixture {
  geometry::Scenario scenario;
  planner::PlanResult plan;
};

const Fixture& fixture(int zones) {
  static std::map<int, std::unique_ptr<Fixture>> cache;
  auto& f = cache[zones];
  if (f) return *f;
  f = std::make_unique<Fixture>();
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  geometry::GeneratorOptions gen;
  gen.zones = zones;
  gen.seed = 7;
  // N = 1000 at a third of N = 24's density (at full density the Gaussian half blocks the
  // diagonal and no path exists in most draws).
  const double side = std::max(1.0, std::sqrt(3.0 * zones / 24.0));
  gen.domain = geometry::Domain{0, side, 0, side};
  gen.goal.position = {side, side};
  for (int seed = 7; seed < 40 && !f->plan.solved; ++seed) {
    gen.seed = seed;
    f->scenario = geometry::generateScenario(gen);
    const geometry::AnalyticChecker checker(f->scenario.zones, f->scenario.domain);
    planner::PlanOptions opt;
    opt.planner = "connect-rrtstar";
    opt.time_budget_s = 1.0;
    f->plan = planner::planPath(f->scenario, checker, opt);
    if (!f->plan.solved) std::fprintf(stderr, "N = %d, seed %d: %s\n", zones, seed, f->plan.message.c_str());
  }
  return *f;
}

void PathRisk(benchmark::State& st) {
  const Fixture& f = fixture(static_cast<int>(st.range(0)));
  if (!f.plan.solved) {
    st.SkipWithError("no path planned");
    return;
  }
  geometry::PathRisk risk;
  for (auto _ : st) {
    risk = geometry::computePathRisk(f.scenario, f.plan.path_pieces);
    benchmark::DoNotOptimize(risk.margin);
  }
  st.counters["zones"] = static_cast<double>(f.scenario.zones.size());
  st.counters["pieces"] = static_cast<double>(f.plan.path_pieces.size());
  st.counters["margin"] = risk.margin;
  st.counters["us_per_zone"] = benchmark::Counter(static_cast<double>(f.scenario.zones.size()) * 1e-6,
                                                  benchmark::Counter::kIsIterationInvariantRate |
                                                      benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(PathRisk)->Arg(24)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
