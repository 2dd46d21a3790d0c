// The cross-check of a path file's stated fields (planner/path_record_check.h, `ezlift verify`).
// Part of the test_plan program (tests/CMakeLists.txt).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/planner/path_io.h"
#include "ezlift/planner/path_record_check.h"
#include "ezlift/planner/plan.h"
#include "planner/plan_test_support.h"

using namespace ezlift;
using namespace ezlift::geometry;
using namespace ezlift::planner;
using namespace ezlift::plan_test;

// verify: every field a path file states must agree with its segments and the scenario.
TEST(PathRecordCheck, EveryStatedFieldIsCrossChecked) {
  const Scenario s = smallScenario();
  const AnalyticChecker checker(s.zones, s.domain);
  PlanOptions opt;
  opt.iterations = 3000;
  const PlanResult r = planPath(s, checker, opt);
  ASSERT_TRUE(r.solved) << r.message;
  const PathRecord good = parsePathRecord(pathRecordToJson(makePathRecord(r, s, opt)), "mem");
  ASSERT_TRUE(good.stated_length && good.stated_waypoints && good.goal_stated);
  {
    const VerificationReport v = verifyPathRecord(good, s);
    EXPECT_TRUE(v.valid) << (v.problems.empty() ? "" : v.problems.front());
  }
  const auto expectProblem = [&](const PathRecord& rec, const std::string& field) {
    const VerificationReport v = verifyPathRecord(rec, s);
    EXPECT_FALSE(v.valid) << field;
    bool named = false;
    for (const auto& p : v.problems) named |= p.rfind(field, 0) == 0;
    EXPECT_TRUE(named) << field << ": " << (v.problems.empty() ? "(none)" : v.problems.front());
  };
  for (double len : {0.5, -1.0, 1e308}) {
    PathRecord b = good;
    b.stated_length = len;
    expectProblem(b, "length");
  }
  PathRecord w = good;
  w.stated_waypoints = std::vector<LiftedState>{{0, 0, 0}, {5, 5, 5}};
  expectProblem(w, "waypoints");
  w = good;
  (*w.stated_waypoints)[1].y += 1e-4;
  expectProblem(w, "waypoints[1]");
  w = good;
  w.stated_waypoints->back().psi += 0.1;
  expectProblem(w, "waypoints[");
  w = good;
  w.stated_waypoints->back().psi += 2.0 * kPi;  // the same heading
  EXPECT_TRUE(verifyPathRecord(w, s).valid);
  PathRecord g = good;
  g.goal.position = {0.5, 0.5};
  expectProblem(g, "goal");
  g = good;
  g.goal.heading.reset();
  expectProblem(g, "goal");
  PathRecord t = good;
  t.time_budget_s = 1.0;  // and iterations
  expectProblem(t, "time_budget_s");
  PathRecord c = good;
  ASSERT_FALSE(c.cost_history.empty());
  c.cost_history.back().length = 0.1;
  expectProblem(c, "cost_history");
  c = good;
  c.cost_history.push_back({c.cost_history.back().time_s + 1.0, c.cost_history.back().length + 1.0});
  expectProblem(c, "cost_history");
  PathRecord f = good;
  f.first_solution_s = 1e6;
  expectProblem(f, "first_solution_s");
  PathRecord k = good;
  k.checker = "octree";
  expectProblem(k, "checker");
  PathRecord sd = good;
  sd.seed = 1ull << 40;
  expectProblem(sd, "seed");
  // Absent fields are not checked: a file with segments alone verifies on those.
  PathRecord bare = good;
  bare.stated_length.reset();
  bare.stated_waypoints.reset();
  bare.goal_stated = false;
  bare.goal = Goal{};
  bare.cost_history.clear();
  bare.first_solution_s.reset();
  EXPECT_TRUE(verifyPathRecord(bare, s).valid);
}
