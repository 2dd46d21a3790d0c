// Google Benchmark timings of the robust Dubins solver on random pairs (positions in [−2, 2]²).
// Rx10:1 is R = 0.1, the scale of the paper's scenarios; Rx10:10 is R = 1, where most pairs are
// within a few R and the CCC words are often feasible (the slower case). shortestDubinsDistance
// is meant for the planner's distance function, its nearest-neighbour hot path.

#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/dubins.h"

namespace {

using ezlift::geometry::LiftedState;

std::vector<LiftedState> randomStates(std::size_t n) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> pos(-2.0, 2.0);
  std::uniform_real_distribution<double> head(0.0, ezlift::geometry::kTwoPi);
  std::vector<LiftedState> out(n);
  for (auto& s : out) s = {pos(rng), pos(rng), head(rng)};
  return out;
}

void BM_ShortestDubinsPath(benchmark::State& state) {
  const double radius = static_cast<double>(state.range(0)) / 10.0;
  const std::vector<LiftedState> states = randomStates(1024);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& a = states[i % states.size()];
    const auto& b = states[(i * 7 + 3) % states.size()];
    benchmark::DoNotOptimize(ezlift::geometry::shortestDubinsPath(a, b, radius).length());
    ++i;
  }
}
BENCHMARK(BM_ShortestDubinsPath)->ArgName("Rx10")->Arg(1)->Arg(10);

void BM_ShortestDubinsDistance(benchmark::State& state) {
  const double radius = static_cast<double>(state.range(0)) / 10.0;
  const std::vector<LiftedState> states = randomStates(1024);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& a = states[i % states.size()];
    const auto& b = states[(i * 7 + 3) % states.size()];
    benchmark::DoNotOptimize(ezlift::geometry::shortestDubinsDistance(a, b, radius));
    ++i;
  }
}
BENCHMARK(BM_ShortestDubinsDistance)->ArgName("Rx10")->Arg(1)->Arg(10);

// The same pairs with a cutoff of 0.5 LU, as a neighbour search asks once it has a good
// candidate: most pairs here are farther apart and cost only the solver's bounds.
void BM_ShortestDubinsDistanceBelow(benchmark::State& state) {
  const double radius = static_cast<double>(state.range(0)) / 10.0;
  const std::vector<LiftedState> states = randomStates(1024);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& a = states[i % states.size()];
    const auto& b = states[(i * 7 + 3) % states.size()];
    benchmark::DoNotOptimize(ezlift::geometry::shortestDubinsDistanceBelow(a, b, radius, 0.5));
    ++i;
  }
}
BENCHMARK(BM_ShortestDubinsDistanceBelow)->ArgName("Rx10")->Arg(1)->Arg(10);

void BM_ShortestDubinsPathToPoint(benchmark::State& state) {
  const std::vector<LiftedState> states = randomStates(1024);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& a = states[i % states.size()];
    const auto& b = states[(i * 7 + 3) % states.size()];
    benchmark::DoNotOptimize(
        ezlift::geometry::shortestDubinsPathToPoint(a, b.position(), 0.1).length());
    ++i;
  }
}
BENCHMARK(BM_ShortestDubinsPathToPoint);

void BM_DubinsPathEnd(benchmark::State& state) {
  const std::vector<LiftedState> states = randomStates(1024);
  std::vector<ezlift::geometry::DubinsPath> paths;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const auto& b = states[(i * 7 + 3) % states.size()];
    paths.push_back(ezlift::geometry::shortestDubinsPath(states[i], b, 0.1));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(paths[i % paths.size()].end().x);
    ++i;
  }
}
BENCHMARK(BM_DubinsPathEnd);

}  // namespace

BENCHMARK_MAIN();
