// ezlift's rrtconnect (planner/dubins_rrt_connect.h) through planPath, with both checkers.
// Part of the test_plan program (tests/CMakeLists.txt).
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/angle.h"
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

// ezlift's rrtconnect (DubinsRRTConnect): the goal tree grows backward, so the paper's goal
// (1, 1, 0), heading out of the domain at its corner, does not trap it.
namespace {

PlanResult planConnect(const Scenario& s, double budget_s = 2.0) {
  const AnalyticChecker checker(s.zones, s.domain);
  PlanOptions opt;
  opt.planner = "rrtconnect";
  opt.time_budget_s = budget_s;  // an upper bound: rrtconnect stops at its first solution
  return planPath(s, checker, opt);
}

}  // namespace

TEST(RrtConnect, SolvesTheDefaultScenarioWithTheCornerGoal) {
  const Scenario s = defaultScenario();
  ASSERT_TRUE(s.goal.heading.has_value());
  const PlanResult r = planConnect(s);
  ASSERT_TRUE(r.solved) << r.message;
  EXPECT_EQ(r.planner, "rrtconnect");
  EXPECT_TRUE(verifyPath(r.path, s).valid);
  expectExactlyAtGoal(r, s);
  EXPECT_GE(r.length, 1.4312 - 1e-4);
  ASSERT_TRUE(r.first_solution_s.has_value());
  EXPECT_LT(r.planning_s, 2.0);  // stopped at its first solution, not at the budget
}

TEST(RrtConnect, SolvesGeneratedScenariosWithTheCornerGoal) {
  // Paper protocol, N = 24, goal (1, 1, 0); seeds whose scenarios rrtconnect solved in 25 of 25
  // runs with different random streams, first solution within 0.2 s.
  for (const std::uint64_t seed : {2u, 4u, 8u}) {
    GeneratorOptions g;
    g.zones = 24;
    g.seed = seed;
    const Scenario s = generateScenario(g);
    const PlanResult r = planConnect(s);
    ASSERT_TRUE(r.solved) << "seed " << seed << ": " << r.message;
    EXPECT_TRUE(verifyPath(r.path, s).valid) << seed;
    expectExactlyAtGoal(r, s);
  }
}

TEST(RrtConnect, FreeGoalHeading) {
  Scenario s = smallScenario();
  s.goal.heading.reset();
  const PlanResult r = planConnect(s);
  ASSERT_TRUE(r.solved) << r.message;
  EXPECT_TRUE(verifyPath(r.path, s).valid);
  expectExactlyAtGoal(r, s);
  GeneratorOptions g;
  g.zones = 24;
  g.seed = 8;
  g.goal.heading.reset();
  const Scenario gs = generateScenario(g);
  const PlanResult gr = planConnect(gs);
  ASSERT_TRUE(gr.solved) << gr.message;
  EXPECT_TRUE(verifyPath(gr.path, gs).valid);
  expectExactlyAtGoal(gr, gs);
}

TEST(RrtConnect, MeshCheckerSolvesAndVerifies) {
  const Scenario s = smallScenario();
  const meshes::MeshWorld world(s.zones, s.domain);
  PlanOptions opt;
  opt.planner = "rrtconnect";
  opt.time_budget_s = 2.0;
  const PlanResult r = planPath(s, world, opt);
  ASSERT_TRUE(r.solved) << r.message;
  EXPECT_TRUE(verifyPath(r.path, s).valid);
  expectExactlyAtGoal(r, s);
}

TEST(RrtConnect, BoxedInStartGivesNoSolution) {
  Scenario s;
  for (int i = 0; i <= 12; ++i) {
    const double a = i * kPi / 24;
    s.zones.push_back(EngagementZone::cardioid({0.35 * std::cos(a), 0.35 * std::sin(a)}, 0.15, 0.149));
  }
  const PlanResult r = planConnect(s, 0.3);
  EXPECT_FALSE(r.solved);
  EXPECT_FALSE(r.message.empty());
}

TEST(RrtConnect, RangeParameter) {
  const Scenario s = smallScenario();
  const AnalyticChecker checker(s.zones, s.domain);
  PlanOptions opt;
  opt.planner = "rrtconnect";
  opt.time_budget_s = 2.0;
  opt.params = {{"range", "0.15"}};
  const PlanResult r = planPath(s, checker, opt);
  ASSERT_TRUE(r.solved) << r.message;
  EXPECT_TRUE(verifyPath(r.path, s).valid);
  for (const char* bad : {"0", "-1", "nan", "abc"}) {
    opt.params = {{"range", bad}};
    EXPECT_THROW(planPath(s, checker, opt), InputError) << bad;
  }
  opt.params = {{"goal_bias", "0.1"}};  // RRT-Connect has no goal bias
  EXPECT_THROW(planPath(s, checker, opt), InputError);
}

TEST(RrtConnect, IntermediateStatesParameter) {
  // intermediate_states=1 also adds the ends of each extension's Dubins pieces as nodes, each
  // sub-edge checked on its own: the paths still pass the verifier, on the small scenario and on
  // the paper's N = 24 scenarios, with both checkers.
  PlanOptions opt;
  opt.planner = "rrtconnect";
  opt.time_budget_s = 2.0;
  opt.params = {{"intermediate_states", "1"}, {"range", "0.5"}};
  const Scenario small = smallScenario();
  const meshes::MeshWorld world(small.zones, small.domain);
  const PlanResult m = planPath(small, world, opt);
  ASSERT_TRUE(m.solved) << m.message;
  EXPECT_TRUE(verifyPath(m.path, small).valid);
  expectExactlyAtGoal(m, small);
  for (const std::uint64_t seed : {2u, 4u, 8u}) {
    GeneratorOptions g;
    g.zones = 24;
    g.seed = seed;
    const Scenario s = generateScenario(g);
    const PlanResult r = planPath(s, AnalyticChecker(s.zones, s.domain), opt);
    ASSERT_TRUE(r.solved) << "seed " << seed << ": " << r.message;
    EXPECT_TRUE(verifyPath(r.path, s).valid) << seed;
    expectExactlyAtGoal(r, s);
  }
  opt.params = {{"intermediate_states", "maybe"}};
  EXPECT_THROW(planPath(small, world, opt), InputError);
}

TEST(RrtConnect, GrowthParameters) {
  // Motion primitives (primitive), retries at half length (backoffs) and restarts from the roots
  // (restart_after), at their extremes: paths still verify and end exactly at the goal.
  GeneratorOptions g;
  g.zones = 24;
  g.seed = 4;
  const Scenario dense = generateScenario(g);
  const Scenario small = smallScenario();
  PlanOptions opt;
  opt.planner = "rrtconnect";
  opt.time_budget_s = 5.0 * kTimeScale;  // an upper bound: it stops at its first solution
  for (const auto& params : std::vector<std::vector<PlannerParam>>{{{"primitive", "1"}},
                                                                   {{"primitive", "0"}, {"backoffs", "0"}},
                                                                   {{"backoffs", "10"}},
                                                                   {{"restart_after", "1"}},
                                                                   {{"restart_after", "0"}}}) {
    opt.params = params;
    for (const Scenario* s : {&small, &dense}) {
      const PlanResult r = planPath(*s, AnalyticChecker(s->zones, s->domain), opt);
      ASSERT_TRUE(r.solved) << params.front().first << "=" << params.front().second << ": " << r.message;
      EXPECT_TRUE(verifyPath(r.path, *s).valid) << params.front().first;
      expectExactlyAtGoal(r, *s);
    }
  }
  for (const auto& bad : std::vector<PlannerParam>{{"primitive", "1.5"},
                                                   {"primitive", "-0.1"},
                                                   {"backoffs", "11"},
                                                   {"backoffs", "-1"},
                                                   {"restart_after", "-1"},
                                                   {"restart_after", "100000001"}}) {
    opt.params = {bad};
    EXPECT_THROW(planPath(small, AnalyticChecker(small.zones, small.domain), opt), InputError)
        << bad.first << "=" << bad.second;
  }
}
