// planPath end to end with the real OMPL and both checkers; every result passes the verifier.
// (The planners' own tests: test_rrt_connect.cpp, test_connect_then_rrtstar.cpp; path files:
// test_path_io.cpp, test_path_record_check.cpp; all one program, test_plan.)
#include <cmath>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/io/input_error.h"
#include "ezlift/meshes/mesh_world.h"
#include "ezlift/planner/plan.h"
#include "planner/plan_test_support.h"

using namespace ezlift;
using namespace ezlift::geometry;
using namespace ezlift::planner;
using namespace ezlift::plan_test;

TEST(Plan, AnalyticCheckerSolvesAndVerifies) {
  const Scenario s = smallScenario();
  const AnalyticChecker checker(s.zones, s.domain);
  PlanOptions opt;
  opt.time_budget_s = 0.5 * kBudgetScale;
  const PlanResult r = planPath(s, checker, opt);
  ASSERT_TRUE(r.solved) << r.message;
  EXPECT_TRUE(verifyPath(r.path, s).valid);
  EXPECT_GE(r.length, 1.4312 - 1e-4);  // the obstacle-free Dubins distance
  EXPECT_LT(r.length, 2.0);
  EXPECT_GT(r.state_checks, 0u);
  EXPECT_GT(r.motion_checks, 0u);
  ASSERT_TRUE(r.first_solution_s.has_value());
  EXPECT_LE(*r.first_solution_s, r.planning_s + 1e-9);
  // The path ends exactly at the goal.
  const LiftedState e = r.path.end();
  EXPECT_NEAR(e.x, 1.0, 1e-9);
  EXPECT_NEAR(e.y, 1.0, 1e-9);
  EXPECT_NEAR(std::abs(angleDifference(e.psi, 0.0)), 0.0, 1e-9);
  // Cost history is non-increasing.
  for (std::size_t i = 1; i < r.cost_history.size(); ++i) EXPECT_LE(r.cost_history[i].length, r.cost_history[i - 1].length + 1e-12);
}

TEST(Plan, MeshCheckerSolvesAndVerifies) {
  const Scenario s = smallScenario();
  const meshes::MeshWorld world(s.zones, s.domain);
  PlanOptions opt;
  opt.time_budget_s = 0.5 * kBudgetScale;
  const PlanResult r = planPath(s, world, opt);
  ASSERT_TRUE(r.solved) << r.message;
  EXPECT_EQ(r.checker, "mesh");
  EXPECT_TRUE(verifyPath(r.path, s).valid);
}

TEST(Plan, EveryPlannerGivesVerifiedPathsOrNothing) {
  const Scenario s = smallScenario();
  const AnalyticChecker checker(s.zones, s.domain);
  int solved = 0;
  for (const auto& name : plannerNames()) {
    PlanOptions opt;
    opt.planner = name;
    opt.time_budget_s = 0.3 * kBudgetScale;
    const PlanResult r = planPath(s, checker, opt);
    if (r.solved) {
      ++solved;
      EXPECT_TRUE(verifyPath(r.path, s).valid) << name;
    }
  }
  EXPECT_GE(solved, 5);
}

TEST(Plan, FreeGoalHeading) {
  Scenario s = smallScenario();
  s.goal.heading.reset();
  const AnalyticChecker checker(s.zones, s.domain);
  PlanOptions opt;
  opt.time_budget_s = 0.3 * kBudgetScale;
  const PlanResult r = planPath(s, checker, opt);
  ASSERT_TRUE(r.solved) << r.message;
  EXPECT_TRUE(verifyPath(r.path, s).valid);
}

TEST(Plan, SeamCrossingGoalHeading) {
  Scenario s = smallScenario();
  s.start = {0.1, 0.1, kTwoPi - 0.2};
  s.goal.position = {0.9, 0.9};
  s.goal.heading = 0.2;  // the path must cross ψ = 0 ≡ 2π somewhere
  const meshes::MeshWorld world(s.zones, s.domain);
  PlanOptions opt;
  opt.time_budget_s = 0.3 * kBudgetScale;
  const PlanResult r = planPath(s, world, opt);
  ASSERT_TRUE(r.solved) << r.message;
  EXPECT_TRUE(verifyPath(r.path, s).valid);
}

TEST(Plan, BoxedInStartGivesNoSolution) {
  Scenario s;
  // The start corner is walled off by overlapping discs swept around it (every heading blocked
  // at some point of every way out).
  for (int i = 0; i <= 12; ++i) {
    const double a = i * kPi / 24;
    s.zones.push_back(EngagementZone::cardioid({0.35 * std::cos(a), 0.35 * std::sin(a)}, 0.15, 0.149));
  }
  const AnalyticChecker checker(s.zones, s.domain);
  PlanOptions opt;
  opt.time_budget_s = 0.3 * kBudgetScale;
  const PlanResult r = planPath(s, checker, opt);
  EXPECT_FALSE(r.solved);
  EXPECT_FALSE(r.message.empty());
}

TEST(Plan, EndpointsInsideAZoneAreBadInput) {
  Scenario s;
  s.zones = {EngagementZone::cardioid({0.05, 0.0}, 0.15)};  // the start flies straight at it
  const AnalyticChecker checker(s.zones, s.domain);
  EXPECT_THROW(planPath(s, checker, {}), InputError);
  Scenario g;
  g.zones = {EngagementZone::cardioid({1.0, 1.0}, 0.15)};
  EXPECT_THROW(planPath(g, AnalyticChecker(g.zones, g.domain), {}), InputError);
}

TEST(Plan, BadOptions) {
  const Scenario s = smallScenario();
  const AnalyticChecker checker(s.zones, s.domain);
  PlanOptions opt;
  opt.planner = "nosuch";
  EXPECT_THROW(planPath(s, checker, opt), InputError);
  opt.planner = "rrtstar";
  opt.params = {{"delay_collision_checking", "0"}};
  EXPECT_THROW(planPath(s, checker, opt), InputError);
  opt.params = {{"no_such_param", "1"}};
  EXPECT_THROW(planPath(s, checker, opt), InputError);
  opt.params = {};
  opt.time_budget_s = -1;
  EXPECT_THROW(planPath(s, checker, opt), InputError);
  // A hand-built scenario is validated like a parsed one (a subnormal turn radius would make the
  // Dubins solver throw from inside OMPL).
  opt.time_budget_s = 0.1;
  Scenario bad = s;
  bad.vehicle.turn_radius = 1e-310;
  EXPECT_THROW(planPath(bad, checker, opt), InputError);
}

TEST(Plan, IntermediateSolutionsAreCompleteVerifiedPaths) {
  // RRT* reports improving solutions goal → start without either end state; each kept path must
  // still run from the exact start to the exact goal and pass the verifier, with the length the
  // cost history gives.
  const Scenario s = smallScenario();
  const AnalyticChecker checker(s.zones, s.domain);
  PlanOptions opt;
  opt.time_budget_s = 0.5 * kBudgetScale;
  opt.keep_intermediate_paths = true;
  const PlanResult r = planPath(s, checker, opt);
  ASSERT_TRUE(r.solved) << r.message;
  ASSERT_FALSE(r.intermediate_paths.empty());
  for (std::size_t i = 0; i < r.intermediate_paths.size(); ++i) {
    const auto report = verifyPath(r.intermediate_paths[i].controls, s);
    EXPECT_TRUE(report.valid) << i << ": " << (report.problems.empty() ? "" : report.problems.front());
    EXPECT_NEAR(r.intermediate_paths[i].controls.length(), r.cost_history[i].length, 1e-6);
  }
}

// Issue 19 item 2, the large theatre: 800 zones (r_max 0.15) uniform in a 10 × 10 domain, start
// (0, 0, 0), goal (10, 10, 0), the mesh checker. The planner finds a path within tens of ms; the
// final re-check once flagged the merged control sequence of a path made of validated pieces and
// discarded it. Now each found path must come back solved and pass the verifier. The 800 zones
// share one mesh, so the world builds in well under a second.
TEST(Plan, LargeTheatreWithTheMeshCheckerReturnsTheFoundPath) {
  Scenario s;
  s.domain = Domain{0.0, 10.0, 0.0, 10.0};
  s.start = {0.0, 0.0, 0.0};
  s.goal.position = {10.0, 10.0};
  s.goal.heading = 0.0;
  std::mt19937_64 rng(19);  // the raw engine output is portable; the mapping to [0, 10) is ours
  const auto uniform = [&rng]() { return 10.0 * static_cast<double>(rng() >> 11) * 0x1p-53; };
  while (s.zones.size() < 800) {
    const Eigen::Vector2d c(uniform(), uniform());
    if (c.norm() < 0.3 || (c - Eigen::Vector2d(10.0, 10.0)).norm() < 0.3) continue;  // endpoints free
    s.zones.push_back(EngagementZone::cardioid(c, 0.15));
  }
  const meshes::MeshWorld world(s.zones, s.domain);
  EXPECT_EQ(world.shapeCount(), 1u);
  for (const char* planner : {"rrtconnect", "hybrid-astar"}) {
    PlanOptions opt;
    opt.planner = planner;
    opt.time_budget_s = 10.0 * kTimeScale;
    opt.stop_at_first_solution = true;
    const PlanResult r = planPath(s, world, opt);
    ASSERT_TRUE(r.first_solution_s.has_value()) << planner << ": the planner found nothing: " << r.message;
    ASSERT_TRUE(r.solved) << planner << ": a found path was discarded: " << r.message;
    EXPECT_TRUE(r.verification.valid) << planner;
    EXPECT_TRUE(verifyPath(r.path, s).valid) << planner;
    EXPECT_TRUE(checkPlannedPath(PlannedPath{r.path, r.path_pieces}, s, world).empty()) << planner;
    const LiftedState e = r.path.end();
    EXPECT_NEAR(e.x, 10.0, 1e-9);
    EXPECT_NEAR(e.y, 10.0, 1e-9);
    // The merged control sequence may be flagged by the conservative re-check (that is what
    // discarded the path once); the validated pieces are what the planner answers for.
    std::cout << planner << ": length " << r.length << ", first solution " << *r.first_solution_s
              << " s, merged re-check: '" << checkPlannedPath(r.path, s, world) << "'\n";
  }
}
