// The free-heading goal (planner/src/free_heading_goal.h, internal): a finite, valid,
// deterministic set of goal headings, which every OMPL planner can exhaust within its budget.
#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>
#include <ompl/base/SpaceInformation.h>

#include "ezlift/geometry/angle.h"
#include "free_heading_goal.h"
#include "ezlift/planner/robust_dubins_state_space.h"

namespace ezlift::planner {
namespace {

// The unit square; states with heading in (lo, hi) (rad, a band) are invalid.
ompl::base::SpaceInformationPtr squareBlocking(double lo, double hi) {
  auto space = std::make_shared<RobustDubinsStateSpace>(0.1);
  ompl::base::RealVectorBounds bounds(2);
  bounds.setLow(0.0);
  bounds.setHigh(1.0);
  space->setBounds(bounds);
  auto si = std::make_shared<ompl::base::SpaceInformation>(space);
  si->setStateValidityChecker([lo, hi](const ompl::base::State* s) {
    const double psi = RobustDubinsStateSpace::toLifted(s).psi;
    return !(psi > lo && psi < hi);
  });
  si->setup();
  return si;
}

TEST(FreeHeadingGoal, HandsOutAFiniteSpreadSetOfHeadings) {
  const auto si = squareBlocking(10.0, 11.0);  // nothing blocked
  FreeHeadingGoal goal(si, {1.0, 1.0});
  // Finite: OMPL's informed samplers, FMT* and BIT* draw maxSampleCount() goals before planning.
  ASSERT_EQ(goal.maxSampleCount(), kFreeHeadingGoalSamples);
  std::set<double> seen;
  auto* state = si->allocState();
  for (unsigned int k = 0; k < 2 * kFreeHeadingGoalSamples; ++k) {
    goal.sampleGoal(state);
    const geometry::LiftedState s = RobustDubinsStateSpace::toLifted(state);
    EXPECT_EQ(s.x, 1.0);
    EXPECT_EQ(s.y, 1.0);
    // Within OMPL's SO(2) bounds [−π, π): a heading of exactly π was refused as "invalid bounds".
    EXPECT_TRUE(si->satisfiesBounds(state)) << s.psi;
    EXPECT_TRUE(goal.isSatisfied(state));
    seen.insert(s.psi);
  }
  si->freeState(state);
  EXPECT_EQ(seen.size(), kFreeHeadingGoalSamples);  // distinct, then repeated
  // Van der Corput order: the first four already cover the four quadrants.
  std::set<int> quadrants;
  for (unsigned int k = 0; k < 4; ++k) {
    quadrants.insert(static_cast<int>(std::floor((FreeHeadingGoal::headingOfSample(k) + geometry::kPi) / (geometry::kPi / 2))));
  }
  EXPECT_EQ(quadrants.size(), 4u);
}

TEST(FreeHeadingGoal, OnlyValidHeadingsEvenInANarrowFreeBand) {
  {
    // Half the circle blocked: only the free half is handed out.
    const auto si = squareBlocking(-0.5, geometry::kPi);
    FreeHeadingGoal goal(si, {1.0, 1.0});
    EXPECT_GT(goal.maxSampleCount(), 0u);
    EXPECT_LT(goal.maxSampleCount(), kFreeHeadingGoalSamples);
    for (double h : goal.headings()) EXPECT_TRUE(h <= -0.5 || h >= geometry::kPi) << h;
  }
  {
    // All but a band of 0.02 rad (narrower than 2π/64) blocked: the fine scan finds it.
    const auto narrow = [] {
      auto space = std::make_shared<RobustDubinsStateSpace>(0.1);
      ompl::base::RealVectorBounds bounds(2);
      bounds.setLow(0.0);
      bounds.setHigh(1.0);
      space->setBounds(bounds);
      auto s = std::make_shared<ompl::base::SpaceInformation>(space);
      s->setStateValidityChecker([](const ompl::base::State* st) {
        const double psi = RobustDubinsStateSpace::toLifted(st).psi;
        return psi > 1.0 && psi < 1.02;
      });
      s->setup();
      return s;
    }();
    FreeHeadingGoal goal(narrow, {0.5, 0.5});
    ASSERT_GT(goal.maxSampleCount(), 0u);
    for (double h : goal.headings()) EXPECT_TRUE(h > 1.0 && h < 1.02) << h;
  }
  {
    // Everything blocked: no goal state at all (planPath then runs no planner).
    const auto si = squareBlocking(-10.0, 10.0);
    FreeHeadingGoal goal(si, {1.0, 1.0});
    EXPECT_EQ(goal.maxSampleCount(), 0u);
    EXPECT_FALSE(goal.canSample());
  }
}

}  // namespace
}  // namespace ezlift::planner
