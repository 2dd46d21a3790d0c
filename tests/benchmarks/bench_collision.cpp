// Collision-query cost, analytic against mesh, at N = 4, 24 and 1000 zones (the 1000-zone domain
// is scaled so the zone density matches N = 24 in the unit square). Prints ns per query; the
// mesh build time and triangle count appear as counters of the Build benchmark (zones with the
// same range function share one mesh: see mesh_world.h). The second argument is the zone model
// (issue 16): 0 cardioid r_max 0.15, 1 BEZ (R 0.1, μ 0.5, r 0.02), 2 a table (that BEZ sampled at
// K = 37); the placement is the paper's for all three.
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/bez_range.h"
#include "ezlift/geometry/table_range.h"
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
  std::vector<MotionPiece> primitives;  // short pieces near zones, as a hybrid A* search checks them
  std::vector<LiftedState> million;  // 2^20 distinct states (the Python batch benchmark's pattern)
};

std::shared_ptr<const RangeModel> zoneModel(int model) {
  const auto bez = std::make_shared<const BezRange>(0.1, 0.5, 0.02);
  if (model == 1) return bez;
  if (model == 2) {
    std::vector<double> v;
    for (int k = 0; k < 37; ++k) v.push_back(bez->range(kPi * k / 36));
    return std::make_shared<const TableRange>(v);
  }
  return nullptr;  // the generator's cardioid
}

Fixture& fixture(const benchmark::State& st) {
  const int zones = static_cast<int>(st.range(0));
  const int model = static_cast<int>(st.range(1));
  static std::map<std::pair<int, int>, std::unique_ptr<Fixture>> cache;
  auto& f = cache[{zones, model}];
  if (f) return *f;
  f = std::make_unique<Fixture>();
  GeneratorOptions gen;
  gen.range = zoneModel(model);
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
  std::uniform_real_distribution<double> primitive(0.005, 0.03), near(0.0, 0.2);
  for (int i = 0; i < 4096; ++i) {
    f->states.push_back({u(rng), u(rng), h(rng)});
    f->pieces.push_back({{u(rng), u(rng), h(rng)}, static_cast<Turn>(i % 3), len(rng), 0.1});
    // A search primitive (hybrid A*'s 0.01-0.02 LU) starting within 0.2 LU of a zone's centre.
    const Eigen::Vector2d c = f->scenario.zones[static_cast<std::size_t>(i) % f->scenario.zones.size()].center();
    const double a = h(rng), r = near(rng);
    f->primitives.push_back({{c.x() + r * std::cos(a), c.y() + r * std::sin(a), h(rng)}, static_cast<Turn>(i % 3),
                             primitive(rng), 0.1});
  }
  for (int i = 0; i < (1 << 20); ++i) f->million.push_back({u(rng), u(rng), h(rng)});
  return *f;
}

void AnalyticState(benchmark::State& st) {
  auto& f = fixture(st);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.analytic->checkState(f.states[i++ & 4095]));
}

void MeshState(benchmark::State& st) {
  auto& f = fixture(st);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.mesh->checkState(f.states[i++ & 4095]));
}

// The same over 2^20 distinct states (not 4096 cycled): the working set of a batch of 10^6
// states, the C++ side of tests/benchmarks/bench_python.py.
void AnalyticStateDistinct(benchmark::State& st) {
  auto& f = fixture(st);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.analytic->checkState(f.million[i++ & ((1 << 20) - 1)]));
}

void MeshStateDistinct(benchmark::State& st) {
  auto& f = fixture(st);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.mesh->checkState(f.million[i++ & ((1 << 20) - 1)]));
}

void AnalyticPiece(benchmark::State& st) {
  auto& f = fixture(st);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.analytic->checkPiece(f.pieces[i++ & 4095]));
}

// The verdict alone (CollisionChecker::isPieceFree: what OMPL's checkMotion asks for) on the same
// pieces, and both queries on short primitives near zones, where a hit is found by a probe
// instead of hundreds of certified steps (docs/design_notes.md, analytic_piece_check.h).
void AnalyticPieceFree(benchmark::State& st) {
  auto& f = fixture(st);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.analytic->isPieceFree(f.pieces[i++ & 4095]));
}

void AnalyticPrimitive(benchmark::State& st) {
  auto& f = fixture(st);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.analytic->checkPiece(f.primitives[i++ & 4095]));
}

void AnalyticPrimitiveFree(benchmark::State& st) {
  auto& f = fixture(st);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.analytic->isPieceFree(f.primitives[i++ & 4095]));
}

void MeshPiece(benchmark::State& st) {
  auto& f = fixture(st);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.mesh->checkPiece(f.pieces[i++ & 4095]));
}

void MeshStraightSegment(benchmark::State& st) {
  auto& f = fixture(st);
  std::size_t i = 0;
  for (auto _ : st) {
    MotionPiece p = f.pieces[i++ & 4095];
    p.turn = Turn::Straight;
    benchmark::DoNotOptimize(f.mesh->checkPiece(p));
  }
}

void Build(benchmark::State& st) {
  auto& f = fixture(st);
  for (auto _ : st) {
    meshes::MeshWorld w(f.scenario.zones, f.scenario.domain);
    benchmark::DoNotOptimize(w.triangleCount());
    st.counters["triangles"] = static_cast<double>(w.triangleCount());
    st.counters["build_s"] = w.buildSeconds();
  }
}

}  // namespace

#define EZLIFT_ZONE_ARGS ArgNames({"N", "model"})->Args({4, 0})->ArgsProduct({{24, 1000}, {0, 1, 2}})
BENCHMARK(AnalyticState)->EZLIFT_ZONE_ARGS;
BENCHMARK(MeshState)->EZLIFT_ZONE_ARGS;
BENCHMARK(AnalyticStateDistinct)->ArgNames({"N", "model"})->Args({24, 0});
BENCHMARK(MeshStateDistinct)->ArgNames({"N", "model"})->Args({24, 0});
BENCHMARK(AnalyticPiece)->EZLIFT_ZONE_ARGS;
BENCHMARK(AnalyticPieceFree)->EZLIFT_ZONE_ARGS;
BENCHMARK(AnalyticPrimitive)->EZLIFT_ZONE_ARGS;
BENCHMARK(AnalyticPrimitiveFree)->EZLIFT_ZONE_ARGS;
BENCHMARK(MeshPiece)->EZLIFT_ZONE_ARGS;
BENCHMARK(MeshStraightSegment)->EZLIFT_ZONE_ARGS;
BENCHMARK(Build)->EZLIFT_ZONE_ARGS->Args({100, 0})->Args({4000, 0})->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
