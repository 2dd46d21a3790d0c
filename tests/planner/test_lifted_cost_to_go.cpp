// The obstacle-aware cost-to-go of hybrid A*'s `obstacle_heuristic` (planner/src/
// lifted_cost_to_go.h), white-box on real problems: zero at the goal, near the Dubins distance
// where nothing is in the way, far more behind a wall of zones, finite and capped in a large
// theatre; and hybrid A* with it returns verified paths after far fewer expansions.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/planner/dubins_hybrid_astar.h"
#include "ezlift/planner/plan.h"
#include "ezlift/planner/problem_setup.h"
#include "ezlift/planner/robust_dubins_state_space.h"
#include "lifted_cost_to_go.h"

using namespace ezlift;
using namespace ezlift::geometry;
using namespace ezlift::planner;
namespace ob = ompl::base;

namespace {

/// A wall of cardioids (R_max 0.15) 0.05 apart on x = 0.5 from y = 0 to 0.7: no heading gets
/// across it (between two neighbours each threatens every heading the other allows), so the way
/// from (0.2, 0.2) to (0.8, 0.2) goes over its top, at least 2·√(0.3² + 0.6²) ≈ 1.34 LU; the
/// open way is 0.6 LU.
Scenario wallScenario(bool with_wall) {
  Scenario s;
  s.start = {0.2, 0.2, 0.0};
  s.goal.position = {0.8, 0.2};
  s.goal.heading = 0.0;
  if (with_wall) {
    for (int i = 0; i <= 14; ++i) s.zones.push_back(EngagementZone::cardioid({0.5, 0.05 * i}, 0.15));
  }
  return s;
}

double fieldAtStart(const Scenario& s, double cell = 0.03, unsigned int headings = 32) {
  const AnalyticChecker checker(s.zones, s.domain);
  ProblemSetup setup(s, checker);
  ob::ScopedState<> goal(setup.spaceInformation());
  RobustDubinsStateSpace::fromLifted(s.goal.state(), goal.get());
  const LiftedCostToGo field(*setup.spaceInformation(), {goal.get()}, cell, headings);
  EXPECT_EQ(field.at(s.goal.state()), 0.0);
  return field.at(s.start);
}

}  // namespace

TEST(LiftedCostToGo, NearTheDubinsDistanceInAnEmptyDomain) {
  // (0, 0, 0) → (1, 1, 0): Dubins 1.4312 LU, straight line 1.4142; the grid's cell centres and
  // its 16 directions move it by a few cells at most.
  Scenario s;
  const double v = fieldAtStart(s);
  EXPECT_GT(v, 1.30);
  EXPECT_LT(v, 1.55);
  const Scenario open = wallScenario(false);
  const double straight = fieldAtStart(open);
  EXPECT_GT(straight, 0.5);
  EXPECT_LT(straight, 0.7);
}

TEST(LiftedCostToGo, AWallOfZonesCostsWhatTheDubinsDistanceIgnores) {
  // Across the wall the cells are blocked (kBlockedFactor times their length); round it, at
  // least 1.34 LU. Either way far more than the open 0.6 LU (measured 1.14 with kBlockedFactor 4).
  const double open = fieldAtStart(wallScenario(false));
  const double walled = fieldAtStart(wallScenario(true));
  EXPECT_GT(walled, 1.5 * open);
  EXPECT_TRUE(std::isfinite(walled));
}

TEST(LiftedCostToGo, LargeTheatreGrowsTheCellsNotTheGrid) {
  Scenario s;
  s.domain = Domain{0.0, 1e4, 0.0, 1e4};
  s.goal.position = {1e4, 1e4};
  const AnalyticChecker checker(s.zones, s.domain);
  ProblemSetup setup(s, checker);
  ob::ScopedState<> goal(setup.spaceInformation());
  RobustDubinsStateSpace::fromLifted(s.goal.state(), goal.get());
  const LiftedCostToGo field(*setup.spaceInformation(), {goal.get()}, 0.03, 32);
  EXPECT_GT(field.cell(), 0.03);
  const double v = field.at(s.start);
  EXPECT_GT(v, 1.3e4);
  EXPECT_LT(v, 1.6e4);
  // States outside the bounds read the nearest cell; NaN reads a cell too (no crash).
  EXPECT_TRUE(std::isfinite(field.at({-5.0, 2e4, 100.0})));
  EXPECT_TRUE(std::isfinite(field.at({NAN, NAN, NAN})));
}

TEST(LiftedCostToGo, RefusesWhatItCannotBuild) {
  Scenario s;
  const AnalyticChecker checker(s.zones, s.domain);
  ProblemSetup setup(s, checker);
  ob::ScopedState<> goal(setup.spaceInformation());
  EXPECT_THROW(LiftedCostToGo(*setup.spaceInformation(), {}, 0.03, 32), std::invalid_argument);
  EXPECT_THROW(LiftedCostToGo(*setup.spaceInformation(), {goal.get()}, 0.0, 32), std::invalid_argument);
  EXPECT_THROW(LiftedCostToGo(*setup.spaceInformation(), {goal.get()}, 0.03, 3), std::invalid_argument);
}

TEST(LiftedCostToGo, HybridAStarWithItExpandsLessBehindTheWall) {
  const Scenario s = wallScenario(true);
  const AnalyticChecker checker(s.zones, s.domain);
  std::uint64_t expanded[2] = {0, 0};
  for (int with = 0; with < 2; ++with) {
    PlanOptions opt;
    opt.planner = "hybrid-astar";
    opt.iterations = 200000;
    opt.params = {{"obstacle_heuristic", with != 0 ? "1" : "0"}};
    const PlanResult r = planPath(s, checker, opt);
    ASSERT_TRUE(r.solved) << r.message;
    EXPECT_TRUE(verifyPath(r.path, s).valid);
    expanded[with] = r.iterations;
  }
  // Measured: 18513 termination checks with the Dubins heuristic alone, 49 with the field (with
  // kBlockedFactor 8; the order of magnitude is what this asserts).
  EXPECT_LT(10 * expanded[1], expanded[0]);
}

// Every `headings` that hybrid A* accepts works with the field (which keeps at least
// kMinHeadings bins); connect-rrtstar's coarse search halves it (1 stays 1).
TEST(LiftedCostToGo, HybridAStarWithFewHeadingCellsStillPlans) {
  const Scenario s = wallScenario(false);
  const AnalyticChecker checker(s.zones, s.domain);
  for (const char* planner : {"hybrid-astar", "connect-rrtstar"}) {
    for (const char* headings : {"1", "2", "3"}) {
      PlanOptions opt;
      opt.planner = planner;
      opt.iterations = 2000;  // connect-rrtstar: RRT-Connect's first path, then hybrid A*'s allowance
      opt.params = {{std::string(planner) == "hybrid-astar" ? "headings" : "astar.headings", headings}};
      if (std::string(planner) == "hybrid-astar") opt.params.push_back({"obstacle_heuristic", "1"});
      const PlanResult r = planPath(s, checker, opt);
      ASSERT_TRUE(r.solved) << planner << " headings " << headings << ": " << r.message;
      EXPECT_TRUE(verifyPath(r.path, s).valid) << planner << " headings " << headings;
    }
  }
}
