#pragma once
// What the planner tests share (test_plan's files; test_hybrid_astar uses the goal check) (tests/CMakeLists.txt): the budget scales of
// sanitizer builds, the small three-zone scenario, and the check that a path ends exactly at the
// goal.
#include <cmath>

#include <gtest/gtest.h>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/engagement_zone.h"
#include "ezlift/geometry/scenario.h"
#include "ezlift/planner/plan.h"

namespace ezlift::plan_test {

// Planning budgets (s an anytime planner runs) are multiplied by this in sanitizer builds
// (tests/CMakeLists.txt).
inline constexpr double kBudgetScale = EZLIFT_TEST_BUDGET_SCALE;
// Wall-clock upper bounds (planners that stop at their first solution) by this one.
inline constexpr double kTimeScale = EZLIFT_TEST_TIME_SCALE;

/// Three cardioid zones (r 0.15) on the diagonal of the unit domain; the default start and goal.
inline geometry::Scenario smallScenario() {
  geometry::Scenario s;
  s.zones = {geometry::EngagementZone::cardioid({0.5, 0.5}, 0.15), geometry::EngagementZone::cardioid({0.3, 0.7}, 0.15),
             geometry::EngagementZone::cardioid({0.7, 0.3}, 0.15)};
  return s;
}

/// The path of `r` ends at the goal of `s` (its heading too, when it states one) within 1e-9.
inline void expectExactlyAtGoal(const planner::PlanResult& r, const geometry::Scenario& s) {
  const geometry::LiftedState e = r.path.end();
  EXPECT_NEAR(e.x, s.goal.position.x(), 1e-9);
  EXPECT_NEAR(e.y, s.goal.position.y(), 1e-9);
  if (s.goal.heading) {
    EXPECT_NEAR(std::abs(geometry::angleDifference(e.psi, *s.goal.heading)), 0.0, 1e-9);
  }
}

}  // namespace ezlift::plan_test
