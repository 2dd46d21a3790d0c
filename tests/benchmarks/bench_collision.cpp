// Collision-query cost, analytic against mesh, at N = 4, 24 and 1000 zones (the 1000-zone domain
// is scaled so the zone density matches N = 24 in the unit square). Prints ns per query; the
// mesh build time and triangle count appear as counters of the Build benchmark (the generator
// gives every zone the same r_max, so the world holds one shared mesh: see mesh_world.h).
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/scenario_generator.h"
#include "ezlift/meshes/mesh_world.h"

using namespace ezlift;
using namespace ezlift::geometry;

namespace {

struct Fixture {
  Scenario scenario;
  std::unique_ptr<AnalyticChecker> analytic;
  std::unique_ptr<meshes::MeshWorld> mesh;
  std::vector<LiftedState> states;
  std::vector<MotionPiece> pieces;
  std::vector<LiftedState> million;  // 2^20 distinct states (the Python batch benchmark's pattern)
};

Fixture& fixture(int zones) {
  static std::map<int, std::unique_ptr<Fixture>> cache;
  auto& f = cache[zones];
  if (f) return *f;
  f = std::make_unique<Fixture>();
  GeneratorOptions gen;
  gen.zones = zones;
  gen.seed = 7;
  const double side = std::sqrt(zones / 24.0) < 1.0 ? 1.0 : std::sqrt(zones / 24.0);
  gen.domain = Domain{0, side, 0, side};
  gen.goal.position = {side, side};
  f->scenario = generateScenario(gen);
  f->analytic = std::make_unique<AnalyticChecker>(f->scenario.zones, f->scenario.domain);
  f->mesh = std::make_unique<meshes::MeshWorld>(f->scenario.zones, f->scenario.domain);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, side), h(0.0, kTwoPi), len(0.0, 0.2);
  for (int i = 0; i < 4096; ++i) {
    f->states.push_back({u(rng), u(rng), h(rng)});
    f->pieces.push_back({{u(rng), u(rng), h(rng)}, static_cast<Turn>(i % 3), len(rng), 0.1});
  }
  for (int i = 0; i < (1 << 20); ++i) f->million.push_back({u(rng), u(rng), h(rng)});
  return *f;
}

void AnalyticState(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.analytic->checkState(f.states[i++ & 4095]));
}

void MeshState(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.mesh->checkState(f.states[i++ & 4095]));
}

// The same over 2^20 distinct states (not 4096 cycled): the working set of a batch of 10^6
// states, the C++ side of tests/benchmarks/bench_python.py.
void AnalyticStateDistinct(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.analytic->checkState(f.million[i++ & ((1 << 20) - 1)]));
}

void MeshStateDistinct(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.mesh->checkState(f.million[i++ & ((1 << 20) - 1)]));
}

void AnalyticPiece(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.analytic->checkPiece(f.pieces[i++ & 4095]));
}

void MeshPiece(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.mesh->checkPiece(f.pieces[i++ & 4095]));
}

void MeshStraightSegment(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  std::size_t i = 0;
  for (auto _ : st) {
    MotionPiece p = f.pieces[i++ & 4095];
    p.turn = Turn::Straight;
    benchmark::DoNotOptimize(f.mesh->checkPiece(p));
  }
}

void Build(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  for (auto _ : st) {
    meshes::MeshWorld w(f.scenario.zones, f.scenario.domain);
    benchmark::DoNotOptimize(w.triangleCount());
    st.counters["triangles"] = static_cast<double>(w.triangleCount());
    st.counters["build_s"] = w.buildSeconds();
  }
}

}  // namespace

BENCHMARK(AnalyticState)->Arg(4)->Arg(24)->Arg(1000);
BENCHMARK(MeshState)->Arg(4)->Arg(24)->Arg(1000);
BENCHMARK(AnalyticStateDistinct)->Arg(24);
BENCHMARK(MeshStateDistinct)->Arg(24);
BENCHMARK(AnalyticPiece)->Arg(4)->Arg(24)->Arg(1000);
BENCHMARK(MeshPiece)->Arg(4)->Arg(24)->Arg(1000);
BENCHMARK(MeshStraightSegment)->Arg(4)->Arg(24)->Arg(1000);
BENCHMARK(Build)->Arg(4)->Arg(24)->Arg(100)->Arg(1000)->Arg(4000)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
