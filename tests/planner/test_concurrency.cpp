// Several threads plan, verify and query at once against one shared MeshWorld, one shared
// AnalyticChecker and one scenario; every answer must equal the single-threaded one. Run under
// ThreadSanitizer by tools/run_tests.sh (build-tsan), where a data race is a failure.
//
// Plans: OMPL seeds each of its generators from one process-wide sequence, so the path a plan
// finds depends on how the threads interleave (plan.h); what must not depend on it is the
// outcome of every check. Each concurrent plan's path is therefore re-checked afterwards on one
// thread (pieces with both checkers, the verifier) and must get the answers the planning thread
// got; the query workloads are compared result by result, bit for bit.
// (tests/meshes/test_mesh_world.cpp covers concurrent mesh queries alone.)
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/geometry/dubins.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/io/input_error.h"
#include "ezlift/meshes/mesh_world.h"
#include "ezlift/planner/plan.h"
#include "run_concurrently.h"

using namespace ezlift;
using namespace ezlift::geometry;

namespace {

bool same(const CollisionResult& a, const CollisionResult& b) {
  return a.free == b.free && a.reason == b.reason && a.zone == b.zone &&
         std::memcmp(&a.arc_length, &b.arc_length, sizeof(double)) == 0;
}

struct Workload {
  std::vector<LiftedState> states;
  std::vector<MotionPiece> pieces;
  std::vector<std::pair<LiftedState, LiftedState>> pairs;  // Dubins queries
};

Workload makeWorkload(const Scenario& s, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(s.domain.x_min, s.domain.x_max), y(s.domain.y_min, s.domain.y_max),
      psi(-kPi, 3 * kPi), len(0.0, 0.4);
  Workload w;
  for (int i = 0; i < n; ++i) {
    const LiftedState a{x(rng), y(rng), psi(rng)}, b{x(rng), y(rng), psi(rng)};
    w.states.push_back(a);
    w.pieces.push_back({a, static_cast<Turn>(i % 3), len(rng), s.vehicle.turn_radius});
    w.pairs.emplace_back(a, b);
  }
  return w;
}

// Every answer of one workload against both checkers (and the Dubins solver), in order.
struct Answers {
  std::vector<CollisionResult> analytic_states, mesh_states, analytic_pieces, mesh_pieces;
  std::vector<double> dubins_lengths;
};

Answers answer(const Workload& w, const CollisionChecker& analytic, const CollisionChecker& mesh, double radius) {
  Answers a;
  for (const auto& s : w.states) {
    a.analytic_states.push_back(analytic.checkState(s));
    a.mesh_states.push_back(mesh.checkState(s));
  }
  for (const auto& p : w.pieces) {
    a.analytic_pieces.push_back(analytic.checkPiece(p));
    a.mesh_pieces.push_back(mesh.checkPiece(p));
  }
  for (const auto& [from, to] : w.pairs) a.dubins_lengths.push_back(shortestDubinsDistance(from, to, radius));
  return a;
}

int mismatches(const Answers& got, const Answers& want) {
  int bad = 0;
  const auto cmp = [&](const std::vector<CollisionResult>& g, const std::vector<CollisionResult>& e) {
    if (g.size() != e.size()) return void(bad += 1000000);
    for (std::size_t i = 0; i < g.size(); ++i) bad += same(g[i], e[i]) ? 0 : 1;
  };
  cmp(got.analytic_states, want.analytic_states);
  cmp(got.mesh_states, want.mesh_states);
  cmp(got.analytic_pieces, want.analytic_pieces);
  cmp(got.mesh_pieces, want.mesh_pieces);
  for (std::size_t i = 0; i < want.dubins_lengths.size(); ++i) {
    bad += (got.dubins_lengths[i] == want.dubins_lengths[i]) ? 0 : 1;
  }
  return bad;
}

// What a planning thread saw, to be compared with a single-threaded re-check afterwards.
struct PlanRecord {
  planner::PlanResult result;
  std::vector<CollisionResult> piece_checks;  // the thread's own checks of its path's pieces
  VerificationReport report;                  // the thread's own verification
};

}  // namespace

TEST(Concurrency, PlansAndQueriesOnSharedWorldsEqualSingleThreaded) {
  const Scenario scenario = defaultScenario();
  const AnalyticChecker analytic(scenario.zones, scenario.domain);
  const meshes::MeshWorld mesh(scenario.zones, scenario.domain, meshes::MeshWorldOptions{4e-3});
  const CollisionChecker* checkers[2] = {&analytic, &mesh};

  constexpr int kThreads = 4;
  std::vector<Workload> workloads;
  std::vector<Answers> expected;
  for (int t = 0; t < kThreads; ++t) {
    workloads.push_back(makeWorkload(scenario, 300, 100 + t));
    expected.push_back(answer(workloads.back(), analytic, mesh, scenario.vehicle.turn_radius));
  }

  // Each thread: plan (analytic or mesh checker), check and verify its path, and answer its
  // workload and a neighbour's, while the other threads do the same.
  std::vector<PlanRecord> plans(kThreads);
  std::vector<int> bad(kThreads, 0);
  std::atomic<int> ready{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      ++ready;
      while (ready.load() < kThreads) std::this_thread::yield();  // start together
      bad[t] += mismatches(answer(workloads[(t + 1) % kThreads], analytic, mesh, scenario.vehicle.turn_radius),
                           expected[(t + 1) % kThreads]);
      planner::PlanOptions opt;
      opt.planner = "rrtstar";  // reliably solves the default scenario at 1500 iterations, whatever the seed order
      opt.iterations = 1500;
      opt.seed = 7;
      const CollisionChecker& checker = *checkers[t % 2];
      PlanRecord& rec = plans[t];
      rec.result = planner::planPath(scenario, checker, opt);
      for (const auto& p : rec.result.path.pieces()) rec.piece_checks.push_back(checker.checkPiece(p));
      rec.report = verifyPath(rec.result.path, scenario);
      bad[t] += mismatches(answer(workloads[t], analytic, mesh, scenario.vehicle.turn_radius), expected[t]);
    });
  }
  for (auto& th : threads) th.join();

  for (int t = 0; t < kThreads; ++t) {
    SCOPED_TRACE("thread " + std::to_string(t));
    EXPECT_EQ(bad[t], 0) << "concurrent query answers differ from the single-threaded ones";
    const PlanRecord& rec = plans[t];
    ASSERT_TRUE(rec.result.solved) << rec.result.message;
    EXPECT_TRUE(rec.result.verification.valid);
    // Single-threaded re-checks of the concurrently planned path give the same answers.
    const CollisionChecker& checker = *checkers[t % 2];
    const auto pieces = rec.result.path.pieces();
    ASSERT_EQ(pieces.size(), rec.piece_checks.size());
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      const CollisionResult again = checker.checkPiece(pieces[i]);
      EXPECT_TRUE(same(again, rec.piece_checks[i])) << "piece " << i;
      EXPECT_TRUE(again.free) << "piece " << i;
      EXPECT_TRUE(analytic.checkPiece(pieces[i]).free) << "piece " << i;
    }
    const VerificationReport report = verifyPath(rec.result.path, scenario);
    EXPECT_EQ(report.valid, rec.report.valid);
    EXPECT_EQ(report.problems, rec.report.problems);
    EXPECT_EQ(report.length, rec.report.length);
    EXPECT_TRUE(report.valid);
  }
}

// The same plan twice on one thread with --iterations gives the same path only for the first
// plan of a process (OMPL's seeding, plan.h); concurrent plans must at least agree on the
// problem: equal endpoints and lengths no shorter than the obstacle-free Dubins distance.
TEST(Concurrency, ConcurrentPlansRespectTheObstacleFreeLowerBound) {
  const Scenario scenario = defaultScenario();
  const AnalyticChecker analytic(scenario.zones, scenario.domain);
  const double lower = shortestDubinsDistance(scenario.start, scenario.goal.state(), scenario.vehicle.turn_radius);
  std::vector<planner::PlanResult> results(3);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < results.size(); ++t) {
    threads.emplace_back([&, t] {
      planner::PlanOptions opt;
      opt.iterations = 1000;
      results[t] = planner::planPath(scenario, analytic, opt);
    });
  }
  for (auto& th : threads) th.join();
  for (const auto& r : results) {
    ASSERT_TRUE(r.solved) << r.message;
    EXPECT_GE(r.length, lower - 1e-9);
    const LiftedState end = r.path.end();
    EXPECT_NEAR(end.x, scenario.goal.position.x(), 1e-6);
    EXPECT_NEAR(end.y, scenario.goal.position.y(), 1e-6);
    EXPECT_NEAR(angleDifference(end.psi, *scenario.goal.heading), 0.0, 1e-6);
  }
}

// PlanOptions::threads: a portfolio of connect-rrtstar searches on two threads sharing one
// checker, under an iteration budget and under a time budget: a verified path, every piece free
// for the analytic checker, every member within its budget; with iterations, every member's
// count is at most the budget.
TEST(Concurrency, PortfolioOfTwoThreadsReturnsAVerifiedPath) {
  const Scenario scenario = defaultScenario();
  const AnalyticChecker analytic(scenario.zones, scenario.domain);
  planner::PlanOptions opt;
  opt.threads = 2;
  opt.iterations = 300;
  opt.seed = 11;
  opt.keep_intermediate_paths = true;
  const planner::PlanResult by_iterations = planner::planPath(scenario, analytic, opt);
  opt.iterations.reset();
  opt.time_budget_s = 0.15;
  const planner::PlanResult by_time = planner::planPath(scenario, analytic, opt);
  for (const planner::PlanResult* r : {&by_iterations, &by_time}) {
    ASSERT_TRUE(r->solved) << r->message;
    EXPECT_TRUE(r->verification.valid);
    EXPECT_TRUE(verifyPath(r->path, scenario).valid);
    for (const auto& p : r->path.pieces()) EXPECT_TRUE(analytic.checkPiece(p).free);
    ASSERT_FALSE(r->cost_history.empty());
    // One path per sample, but for a last sample planPath adds for the final (shortened) length.
    EXPECT_LE(r->intermediate_paths.size(), r->cost_history.size());
    EXPECT_GE(r->intermediate_paths.size() + 1, r->cost_history.size());
    for (std::size_t i = 1; i < r->cost_history.size(); ++i) {
      EXPECT_LT(r->cost_history[i].length, r->cost_history[i - 1].length);
      EXPECT_GE(r->cost_history[i].time_s, r->cost_history[i - 1].time_s);
    }
    EXPECT_NEAR(r->cost_history.back().length, r->length, 1e-9);
  }
  EXPECT_LE(by_iterations.iterations, 300u);
  EXPECT_LT(by_time.planning_s, 0.15 + 1.0);  // both threads stopped at the budget (slack for CI load)
}

// The default (PlanOptions::threads = 0) runs one connect-rrtstar search per hardware thread and
// one for a planner that runs on one. (That it is the plan of the explicit count for a seed:
// tests/cli/test_cli_planners.sh, one process per plan, as OMPL seeds once per process.)
TEST(Concurrency, TheDefaultRunsOneSearchPerHardwareThread) {
  const Scenario scenario = defaultScenario();
  const AnalyticChecker analytic(scenario.zones, scenario.domain);
  planner::PlanOptions opt;
  EXPECT_EQ(opt.threads, 0u);
  EXPECT_EQ(opt.planner, "connect-rrtstar");
  opt.iterations = 300;
  opt.seed = 11;
  const planner::PlanResult by_default = planner::planPath(scenario, analytic, opt);
  ASSERT_TRUE(by_default.solved) << by_default.message;
  EXPECT_EQ(by_default.threads, planner::hardwarePlanThreads());
  EXPECT_GE(planner::hardwarePlanThreads(), 1u);
  EXPECT_LE(planner::hardwarePlanThreads(), std::max(1u, std::thread::hardware_concurrency()));
  EXPECT_TRUE(verifyPath(by_default.path, scenario).valid);
  opt.planner = "rrtstar";
  EXPECT_EQ(planner::planPath(scenario, analytic, opt).threads, 1u);
}

// A worker's exception stops the others (which poll `stop`) and reaches the caller after every
// thread is joined; the lowest-numbered task's exception wins.
TEST(Concurrency, RunConcurrentlyPropagatesAWorkersException) {
  std::atomic<bool> stop{false};
  std::vector<int> finished(4, 0);
  const auto task = [&](std::size_t i) {
    if (i == 2) throw std::runtime_error("task 2");
    if (i == 3) throw std::logic_error("task 3");
    while (!stop.load()) std::this_thread::yield();
    finished[i] = 1;
  };
  try {
    planner::runConcurrently(4, task, stop);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task 2");
  }
  EXPECT_TRUE(stop.load());
  EXPECT_EQ(finished, (std::vector<int>{1, 1, 0, 0}));
}

// Bad thread counts are refused naming PlanOptions::threads; 0 runs the others single-threaded.
TEST(Concurrency, ThreadCountsOutsideTheirRangeAreRefused) {
  const Scenario scenario = defaultScenario();
  const AnalyticChecker analytic(scenario.zones, scenario.domain);
  planner::PlanOptions opt;
  opt.iterations = 50;
  opt.threads = planner::kMaxPlanThreads + 1;
  const auto field = [&](const planner::PlanOptions& o) {
    try {
      (void)planner::planPath(scenario, analytic, o);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(field(opt), "PlanOptions::threads");
  opt.threads = 1000000000;
  EXPECT_EQ(field(opt), "PlanOptions::threads");
  opt.threads = 2;
  opt.planner = "rrtstar";
  EXPECT_EQ(field(opt), "PlanOptions::threads");
  opt.planner = "hybrid-astar";
  EXPECT_EQ(field(opt), "PlanOptions::threads");
  opt.threads = 0;  // all hardware threads: one for a planner that runs on one
  EXPECT_EQ(field(opt), "(accepted)");
  opt.planner = "rrtconnect";
  opt.threads = 2;
  EXPECT_EQ(field(opt), "(accepted)");
}
