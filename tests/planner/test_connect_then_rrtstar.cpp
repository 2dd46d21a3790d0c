// connect-rrtstar (planner/connect_then_rrtstar.h) through planPath, with both checkers.
// Part of the test_plan program (tests/CMakeLists.txt).
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include <gtest/gtest.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/geometry/scenario_generator.h"
#include "ezlift/io/input_error.h"
#include "ezlift/meshes/mesh_world.h"
#include "ezlift/planner/plan.h"
#include "planner/plan_test_support.h"

using namespace ezlift;
using namespace ezlift::geometry;
using namespace ezlift::planner;
using namespace ezlift::plan_test;

// connect-rrtstar (ConnectThenRRTstar): RRT-Connect's first path, then informed RRT*.
namespace {

/// Monte Carlo scenario 33 of N = 4 (study seed 1): two zones guard the corner goal (1, 1, 0);
/// RRT* alone needed 4.7 s for its first path, informed RRT* 2.1 s.
Scenario guardedCornerScenario() {
  Scenario s;
  for (const auto& c : {Eigen::Vector2d(0.9665705941016293, 0.1529175538868507),
                        Eigen::Vector2d(0.7956003800600254, 0.913827862158649),
                        Eigen::Vector2d(0.5500124883496824, 0.764941988799974),
                        Eigen::Vector2d(0.8404292908171417, 0.7147024723300129)}) {
    s.zones.push_back(EngagementZone::cardioid(c, 0.15));
  }
  return s;
}

// A scenario of the Monte Carlo study (`ezlift generate --zones ZONES --seed SEED`).
Scenario studyScenario(std::size_t zones, std::uint64_t seed) {
  GeneratorOptions gen;
  gen.zones = zones;
  gen.seed = seed;
  return generateScenario(gen);
}

// connect-rrtstar bounded by `iterations` (per member), seed 1.
PlanOptions connectRrtStarFor(std::uint64_t iterations) {
  PlanOptions opt;
  opt.planner = "connect-rrtstar";
  opt.iterations = iterations;
  opt.seed = 1;
  opt.threads = 1;  // one search (the default is all hardware threads)
  return opt;
}

}  // namespace

TEST(ConnectRrtStar, SolvesTheGuardedCornerQuicklyAndKeepsImproving) {
  const Scenario s = guardedCornerScenario();
  const AnalyticChecker analytic(s.zones, s.domain);
  const meshes::MeshWorld world(s.zones, s.domain);
  for (const CollisionChecker* checker : {static_cast<const CollisionChecker*>(&analytic),
                                          static_cast<const CollisionChecker*>(&world)}) {
    PlanOptions opt;
    opt.planner = "connect-rrtstar";
    opt.iterations = 4000;
    opt.keep_intermediate_paths = true;
    const PlanResult r = planPath(s, *checker, opt);
    ASSERT_TRUE(r.solved) << checker->name() << ": " << r.message;
    EXPECT_EQ(r.planner, "connect-rrtstar");
    EXPECT_TRUE(verifyPath(r.path, s).valid) << checker->name();
    expectExactlyAtGoal(r, s);
    ASSERT_FALSE(r.cost_history.empty());
    for (std::size_t i = 1; i < r.cost_history.size(); ++i) {
      EXPECT_LT(r.cost_history[i].length, r.cost_history[i - 1].length) << "reported costs decrease";
    }
    // The returned path is the cheapest of both planners' solutions.
    EXPECT_NEAR(r.length, r.cost_history.back().length, 1e-9);
    for (const auto& p : r.intermediate_paths) EXPECT_TRUE(verifyPath(p.controls, s).valid);
  }
}

TEST(ConnectRrtStar, ParametersOfBothPlanners) {
  const Scenario s = defaultScenario();
  const AnalyticChecker checker(s.zones, s.domain);
  PlanOptions opt;
  opt.planner = "connect-rrtstar";
  opt.iterations = 2000;
  opt.params = {{"connect.range", "0.2"}, {"connect.intermediate_states", "1"}, {"range", "0.25"}};
  const PlanResult r = planPath(s, checker, opt);
  ASSERT_TRUE(r.solved) << r.message;
  EXPECT_TRUE(verifyPath(r.path, s).valid);
  // Their new parameters (determinism with them: tests/cli/test_cli.sh, one run per process,
  // as OMPL seeds once per process).
  opt.params = {{"restarts", "4"}, {"connect.primitive", "0.5"}, {"connect.backoffs", "2"}};
  const PlanResult a = planPath(s, checker, opt);
  ASSERT_TRUE(a.solved) << a.message;
  EXPECT_TRUE(verifyPath(a.path, s).valid);
  for (const auto& params : std::vector<std::vector<PlannerParam>>{{{"hybrid_astar", "0"}},
                                                                   {{"astar.step", "0.02"}, {"astar.headings", "48"}}}) {
    opt.params = params;
    const PlanResult h = planPath(s, checker, opt);
    ASSERT_TRUE(h.solved) << params.front().first << ": " << h.message;
    EXPECT_TRUE(verifyPath(h.path, s).valid) << params.front().first;
  }
  for (const auto& bad : std::vector<PlannerParam>{{"connect.range", "-1"},
                                                   {"delay_collision_checking", "0"},
                                                   {"connect.goal_bias", "0.1"},
                                                   {"restarts", "65"},
                                                   {"restarts", "-1"},
                                                   {"perturbation_rounds", "1001"},
                                                   {"connect.primitive", "2"},
                                                   {"hybrid_astar", "2"},
                                                   {"astar.step", "0"},
                                                   {"astar.weight", "0.9"}}) {
    opt.params = {bad};
    EXPECT_THROW(planPath(s, checker, opt), InputError) << bad.first;
  }
}

TEST(ConnectRrtStar, HybridAStarFindsTheLeftEdgeCorridor) {
  // Monte Carlo scenario 47 of N = 24 (study seed 1): the only known path runs along the domain's
  // left edge in a corridor a few hundredths wide. connect-rrtstar without hybrid A* needed 5.7 s
  // for its first path in the 100-scenario study; with it, the first path comes within the
  // first few thousand termination checks (deterministic: hybrid A* draws no random numbers, and
  // the turns are counted in termination checks), and RRT* then refines it.
  GeneratorOptions g;
  g.zones = 24;
  g.seed = 3637797554469299318ull;
  const Scenario s = generateScenario(g);
  PlanOptions opt;
  opt.planner = "connect-rrtstar";
  opt.iterations = 20000;
  opt.keep_intermediate_paths = true;
  const PlanResult r = planPath(s, AnalyticChecker(s.zones, s.domain), opt);
  ASSERT_TRUE(r.solved) << r.message;
  EXPECT_TRUE(verifyPath(r.path, s).valid);
  expectExactlyAtGoal(r, s);
  ASSERT_FALSE(r.cost_history.empty());
  EXPECT_LT(r.cost_history.front().iteration, 5000u);
  for (std::size_t i = 1; i < r.cost_history.size(); ++i) EXPECT_LT(r.cost_history[i].length, r.cost_history[i - 1].length);
  for (const auto& p : r.intermediate_paths) EXPECT_TRUE(verifyPath(p.controls, s).valid);
}

TEST(ConnectRrtStar, RestartsSeedRrtStarWithShortcutPaths) {
  // With and without restarts: every reported path verifies, reported costs decrease, and the
  // first RRT-Connect path is followed at once by its shortcut (the seed of RRT*'s tree).
  const Scenario s = guardedCornerScenario();
  const AnalyticChecker checker(s.zones, s.domain);
  for (const char* restarts : {"0", "3", "8"}) {  // with and without perturbation (below); 8 restarts leave RRT* some of the 3000 checks
    PlanOptions opt;
    opt.planner = "connect-rrtstar";
    opt.iterations = 3000;
    opt.keep_intermediate_paths = true;
    opt.params = {{"restarts", restarts}, {"perturbation_rounds", restarts[0] == '0' ? "0" : "40"}};
    const PlanResult r = planPath(s, checker, opt);
    ASSERT_TRUE(r.solved) << restarts << ": " << r.message;
    EXPECT_TRUE(verifyPath(r.path, s).valid) << restarts;
    expectExactlyAtGoal(r, s);
    ASSERT_GE(r.cost_history.size(), 2u) << restarts << ": RRT-Connect's path and a shorter one";
    for (std::size_t i = 1; i < r.cost_history.size(); ++i) {
      EXPECT_LT(r.cost_history[i].length, r.cost_history[i - 1].length) << restarts;
    }
    EXPECT_NEAR(r.length, r.cost_history.back().length, 1e-9);
    for (const auto& p : r.intermediate_paths) EXPECT_TRUE(verifyPath(p.controls, s).valid) << restarts;
  }
}

// The coarse hybrid A* (cells, primitives and heading bins twice hybrid A*'s) finds the gap of
// a Monte Carlo tail scenario (N = 24, scenario 187 of study seed 1) within iterations where
// RRT-Connect and the fine hybrid A* have not; its path verifies and ends at the goal.
TEST(ConnectRrtStar, CoarseHybridAStarFindsAWideEnoughGapSooner) {
  const Scenario s = studyScenario(24, 15208308095255212238ull);
  const AnalyticChecker checker(s.zones, s.domain);
  PlanOptions opt = connectRrtStarFor(10000);
  opt.params = {{"coarse_astar", "0"}};
  const PlanResult fine = planPath(s, checker, opt);
  EXPECT_FALSE(fine.solved) << "found without the coarse search: pick a harder scenario for this test";
  opt.params.clear();
  const PlanResult coarse = planPath(s, checker, opt);
  ASSERT_TRUE(coarse.solved) << coarse.message;
  EXPECT_TRUE(verifyPath(coarse.path, s).valid);
  expectExactlyAtGoal(coarse, s);
}

// coarse_shifted_grids reaches the coarse hybrid A* (its first grid is exhausted on N = 32
// scenario 71, a shifted one gets through: HybridAStar.ShiftedGridsFindWhatTheFirstGridPruned),
// and the path is verified as any other; out of range is refused.
TEST(ConnectRrtStar, CoarseShiftedGridsPlanVerifiedPaths) {
  const Scenario s = studyScenario(32, 16404741031934408464ull);
  const AnalyticChecker checker(s.zones, s.domain);
  PlanOptions opt = connectRrtStarFor(24000);
  opt.params = {{"coarse_shifted_grids", "1000"}};
  const PlanResult r = planPath(s, checker, opt);
  ASSERT_TRUE(r.solved) << r.message;
  EXPECT_TRUE(verifyPath(r.path, s).valid);
  expectExactlyAtGoal(r, s);
  opt.params = {{"coarse_shifted_grids", "1000001"}};
  EXPECT_THROW(planPath(s, checker, opt), InputError);
}

// The portfolio's members are different searches: member 1's hybrid A* weighs its heuristic
// twice as much as member 0's, and gets through a narrow passage of the Monte Carlo study's tail
// (N = 32, scenario 15 of study seed 1) that member 0 alone misses within the same iterations
// when hybrid A* has the Dubins heuristic alone. (Before, member 1 searched with RRT-Connect
// alone and missed it too.) With the obstacle-aware heuristic (the default) one member finds it.
TEST(ConnectRrtStar, PortfolioMembersRunDifferentHybridAStarSearches) {
  const Scenario s = studyScenario(32, 12228674126931887138ull);
  const AnalyticChecker checker(s.zones, s.domain);
  PlanOptions opt = connectRrtStarFor(30000);
  opt.stop_at_first_solution = true;
  opt.params = {{"astar.obstacle_heuristic", "0"}};
  const PlanResult one = planPath(s, checker, opt);
  EXPECT_FALSE(one.solved) << "member 0 alone now finds it: pick a harder scenario for this test";
  opt.threads = 2;
  const PlanResult two = planPath(s, checker, opt);
  ASSERT_TRUE(two.solved) << two.message;
  EXPECT_TRUE(verifyPath(two.path, s).valid);
  expectExactlyAtGoal(two, s);
  opt.threads = 1;
  opt.params.clear();
  const PlanResult guided = planPath(s, checker, opt);
  ASSERT_TRUE(guided.solved) << guided.message;
  EXPECT_TRUE(verifyPath(guided.path, s).valid);
  expectExactlyAtGoal(guided, s);
}

// alternate_heuristics (the default): member 1 of a two-thread portfolio searches with the
// Dubins heuristic alone where member 0 takes the obstacle-aware one. On a Monte Carlo tail
// scenario (N = 16, scenario 133 of study seed 1) the obstacle-aware search is led into a pocket
// (hybrid A* alone: 285191 motion checks to its first path, against 14912 with the Dubins
// heuristic), so within the same iterations only the portfolio whose members differ in their
// heuristic finds a path, and it verifies.
TEST(ConnectRrtStar, PortfolioMembersAlternateTheirHeuristic) {
  const Scenario s = studyScenario(16, 11294964487437414503ull);
  const AnalyticChecker checker(s.zones, s.domain);
  PlanOptions opt = connectRrtStarFor(20000);
  opt.stop_at_first_solution = true;
  opt.threads = 2;
  opt.params = {{"alternate_heuristics", "0"}};
  const PlanResult same = planPath(s, checker, opt);
  EXPECT_FALSE(same.solved) << "found with one heuristic: pick a harder scenario for this test";
  opt.params.clear();
  const PlanResult alternating = planPath(s, checker, opt);
  ASSERT_TRUE(alternating.solved) << alternating.message;
  EXPECT_EQ(alternating.threads, 2u);
  EXPECT_TRUE(verifyPath(alternating.path, s).valid);
  expectExactlyAtGoal(alternating, s);
  opt.params = {{"alternate_heuristics", "2"}};
  EXPECT_THROW(planPath(s, checker, opt), InputError);
}
