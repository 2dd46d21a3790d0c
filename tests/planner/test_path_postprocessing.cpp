// shortcutPath and perturbWaypoints on the real OMPL space information with ezlift's Dubins space
// and sound motion validation: they never make a path invalid, never make it longer and never
// move its ends.
#include <memory>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/RandomNumbers.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/scenario.h"
#include "ezlift/planner/dubins_motion_validator.h"
#include "ezlift/planner/path_shortcut.h"
#include "ezlift/planner/robust_dubins_state_space.h"
#include "ezlift/planner/waypoint_perturbation.h"
#include "ezlift/planner/zone_validity_checker.h"

using namespace ezlift;
using namespace ezlift::geometry;
using namespace ezlift::planner;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

struct Problem {
  explicit Problem(std::vector<EngagementZone> zones) : checker(zones, Domain{}) {
    auto space = std::make_shared<RobustDubinsStateSpace>(0.1);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0.0);
    bounds.setHigh(1.0);
    space->setBounds(bounds);
    si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(std::make_shared<ZoneValidityChecker>(si, checker));
    si->setMotionValidator(std::make_shared<DubinsMotionValidator>(si, checker));
    si->setup();
    objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  }
  og::PathGeometric path(const std::vector<LiftedState>& states) const {
    og::PathGeometric p(si);
    ob::State* s = si->allocState();
    for (const LiftedState& l : states) {
      RobustDubinsStateSpace::fromLifted(l, s);
      p.append(s);
    }
    si->freeState(s);
    return p;
  }
  bool everyMotionValid(const og::PathGeometric& p) const {
    for (std::size_t i = 1; i < p.getStateCount(); ++i) {
      if (!si->checkMotion(p.getState(i - 1), p.getState(i))) return false;
    }
    return true;
  }
  AnalyticChecker checker;
  ob::SpaceInformationPtr si;
  ob::OptimizationObjectivePtr objective;
};

}  // namespace

TEST(PathShortcut, RemovesDetoursAndKeepsTheEnds) {
  const Problem problem({});
  og::PathGeometric p = problem.path({{0, 0, 0}, {0.3, 0.6, 2.0}, {0.6, 0.2, -1.0}, {0.5, 0.8, 1.5}, {1, 1, 0}});
  ASSERT_TRUE(problem.everyMotionValid(p));
  const double before = p.cost(problem.objective).value();
  const std::size_t removed = shortcutPath(*problem.si, *problem.objective, p);
  EXPECT_EQ(removed, 3u);  // nothing in the way: start → goal directly
  ASSERT_EQ(p.getStateCount(), 2u);
  EXPECT_TRUE(problem.si->equalStates(p.getState(0), problem.path({{0, 0, 0}}).getState(0)));
  EXPECT_TRUE(problem.si->equalStates(p.getState(1), problem.path({{1, 1, 0}}).getState(0)));
  EXPECT_LT(p.cost(problem.objective).value(), before);
  EXPECT_TRUE(problem.everyMotionValid(p));
  // Two states or fewer: nothing to remove.
  EXPECT_EQ(shortcutPath(*problem.si, *problem.objective, p), 0u);
}

TEST(PathShortcut, StopsWhenItsTerminationConditionHoldsAndKeepsTheRest) {
  // A budget that has run out: no motion is checked, nothing is removed. (At 4000 zones the
  // unbounded pass once ran 11 s past a 1 s budget.)
  const Problem problem({EngagementZone::cardioid({0.5, 0.5}, 0.3, 0.1)});
  const std::vector<LiftedState> detour{{0, 0, 0}, {0.05, 0.45, 1.4}, {0.2, 0.8, 0.8}, {0.55, 0.95, 0.0}, {0.8, 1.0, 0.0}, {1, 1, 0}};
  og::PathGeometric p = problem.path(detour);
  ASSERT_TRUE(problem.everyMotionValid(p));
  const ob::MotionValidatorPtr& mv = problem.si->getMotionValidator();
  const auto checks = [&] { return mv->getValidMotionCount() + mv->getInvalidMotionCount(); };
  unsigned int evaluations = 0;
  const ob::PlannerTerminationCondition done([&] { ++evaluations; return true; });
  const unsigned int before = checks();
  EXPECT_EQ(shortcutPath(*problem.si, *problem.objective, p, &done), 0u);
  EXPECT_EQ(checks(), before);
  EXPECT_EQ(evaluations, 1u) << "the pass stops at its first evaluation";
  EXPECT_EQ(p.getStateCount(), detour.size());
  // A budget of k evaluations allows at most 16 k motion checks; the path stays valid, its ends
  // unchanged, no longer than before and never shorter than after the full pass (which makes the
  // same first decisions, then more).
  const double full = [&] {
    og::PathGeometric q = problem.path(detour);
    shortcutPath(*problem.si, *problem.objective, q);
    return q.cost(problem.objective).value();
  }();
  for (unsigned int k = 1; k <= 3; ++k) {
    og::PathGeometric q = problem.path(detour);
    unsigned int left = k;
    const ob::PlannerTerminationCondition budget([&] { return left == 0 || (--left, false); });
    const unsigned int at = checks();
    shortcutPath(*problem.si, *problem.objective, q, &budget);
    EXPECT_LE(checks() - at, 16 * k) << k;
    EXPECT_TRUE(problem.everyMotionValid(q)) << k;
    EXPECT_TRUE(problem.si->equalStates(q.getState(0), p.getState(0)));
    EXPECT_TRUE(problem.si->equalStates(q.getState(q.getStateCount() - 1), p.getState(p.getStateCount() - 1)));
    EXPECT_LE(q.cost(problem.objective).value(), p.cost(problem.objective).value() + 1e-12) << k;
    EXPECT_GE(q.cost(problem.objective).value(), full - 1e-12) << k;
  }
}

TEST(PathShortcut, NeverCutsThroughAZoneAndNeverLengthens) {
  // A zone on the diagonal: the direct motion is blocked; random valid detours around it keep
  // a valid, no longer path under shortcutting.
  const Problem problem({EngagementZone::cardioid({0.5, 0.5}, 0.3, 0.1)});
  ASSERT_FALSE(problem.si->checkMotion(problem.path({{0, 0, 0}}).getState(0), problem.path({{1, 1, 0}}).getState(0)));
  ompl::RNG rng(7);
  int tried = 0;
  int shortened = 0;
  for (int trial = 0; trial < 4000 && tried < 60; ++trial) {
    std::vector<LiftedState> states{{0, 0, 0}};
    const bool above = rng.uniform01() < 0.5;
    for (int k = 1; k <= 4; ++k) {
      const double t = k / 5.0 + rng.uniformReal(-0.05, 0.05);
      const double off = rng.uniformReal(0.12, 0.28);
      states.push_back({above ? t - off : t + off, above ? t + off : t - off, 0.785 + rng.uniformReal(-1.0, 1.0)});
    }
    states.push_back({1, 1, 0});
    og::PathGeometric p = problem.path(states);
    if (!problem.everyMotionValid(p)) continue;  // only valid detours are inputs
    ++tried;
    const double before = p.cost(problem.objective).value();
    const std::size_t n = p.getStateCount();
    const std::size_t removed = shortcutPath(*problem.si, *problem.objective, p);
    EXPECT_EQ(p.getStateCount(), n - removed);
    EXPECT_GE(p.getStateCount(), 3u) << "the zone blocks the direct motion";
    EXPECT_TRUE(problem.everyMotionValid(p)) << trial;
    EXPECT_LE(p.cost(problem.objective).value(), before) << trial;
    if (removed > 0) ++shortened;
  }
  EXPECT_GE(tried, 20);
  EXPECT_GT(shortened, 0);
}

TEST(WaypointPerturbation, ShortensAroundAZoneAndKeepsEveryMotionValid) {
  const Problem problem({EngagementZone::cardioid({0.5, 0.5}, 0.3, 0.1)});
  // A detour far above the zone: shortcutting cannot pass it (the direct motion is blocked),
  // moving its states toward the zone can.
  og::PathGeometric p = problem.path({{0, 0, 0}, {0.15, 0.75, 1.2}, {0.6, 0.95, 0.0}, {1, 1, 0}});
  ASSERT_TRUE(problem.everyMotionValid(p));
  const double before = p.cost(problem.objective).value();
  ompl::RNG rng(3);
  const std::size_t moves = perturbWaypoints(*problem.si, *problem.objective, p, rng, 200, 0.05, 0.1);
  EXPECT_GT(moves, 0u);
  EXPECT_EQ(p.getStateCount(), 4u);  // states move, none is added or removed
  EXPECT_LT(p.cost(problem.objective).value(), before - 0.01);
  EXPECT_TRUE(problem.everyMotionValid(p));
  EXPECT_TRUE(problem.si->equalStates(p.getState(0), problem.path({{0, 0, 0}}).getState(0)));
  EXPECT_TRUE(problem.si->equalStates(p.getState(3), problem.path({{1, 1, 0}}).getState(0)));
  // Deterministic for a given generator state; bad steps are refused.
  og::PathGeometric q = problem.path({{0, 0, 0}, {0.15, 0.75, 1.2}, {0.6, 0.95, 0.0}, {1, 1, 0}});
  ompl::RNG same(3);
  perturbWaypoints(*problem.si, *problem.objective, q, same, 200, 0.05, 0.1);
  for (std::size_t i = 0; i < p.getStateCount(); ++i) EXPECT_TRUE(problem.si->equalStates(p.getState(i), q.getState(i)));
  EXPECT_THROW(perturbWaypoints(*problem.si, *problem.objective, q, rng, 1, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(perturbWaypoints(*problem.si, *problem.objective, q, rng, 1, 0.05, -1.0), std::invalid_argument);
}
