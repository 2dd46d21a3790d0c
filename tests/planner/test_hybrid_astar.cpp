// ezlift's hybrid A* (DubinsHybridAStar, planner `hybrid-astar`) on the real OMPL space
// information with ezlift's Dubins space and both checkers: every path passes the verifier and
// ends exactly at the goal; the search is deterministic, resumes across solve() calls, and
// reports an exhausted grid (ABORT) instead of a path that does not exist.
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/geometry/scenario_generator.h"
#include "ezlift/meshes/mesh_world.h"
#include "ezlift/planner/dubins_hybrid_astar.h"
#include "ezlift/planner/dubins_motion_validator.h"
#include "ezlift/planner/plan.h"
#include "ezlift/planner/robust_dubins_state_space.h"
#include "ezlift/planner/zone_validity_checker.h"
#include "planner/plan_test_support.h"

using namespace ezlift;
using namespace ezlift::geometry;
using ezlift::plan_test::expectExactlyAtGoal;
using namespace ezlift::planner;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

Scenario smallScenario() {
  Scenario s;
  s.zones = {EngagementZone::cardioid({0.5, 0.5}, 0.15), EngagementZone::cardioid({0.3, 0.7}, 0.15),
             EngagementZone::cardioid({0.7, 0.3}, 0.15)};
  return s;
}

Scenario generated(int zones, std::uint64_t seed) {
  GeneratorOptions g;
  g.zones = zones;
  g.seed = seed;
  return generateScenario(g);
}

/// Monte Carlo scenario 47 of N = 24 (study seed 1): the only path found runs along the domain's
/// left edge, in a corridor a few hundredths of a unit wide; RRT-Connect found it in 3 of 6
/// ten-second runs, the 100-scenario study's connect-rrtstar only after 5.7 s.
Scenario leftEdgeCorridorScenario() { return generated(24, 3637797554469299318ull); }

PlanResult planAStar(const Scenario& s, const CollisionChecker& checker, std::vector<PlannerParam> params = {}) {
  PlanOptions opt;
  opt.planner = "hybrid-astar";
  opt.iterations = 200000;  // an upper bound: it stops at its first solution or an exhausted grid
  opt.params = std::move(params);
  return planPath(s, checker, opt);
}

// The OMPL problem on ezlift's space, built by hand, for the planner's own API.
struct HybridProblem {
  explicit HybridProblem(const Scenario& s) : checker(s.zones, s.domain) {
    auto space = std::make_shared<RobustDubinsStateSpace>(s.vehicle.turn_radius);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, s.domain.x_min);
    bounds.setLow(1, s.domain.y_min);
    bounds.setHigh(0, s.domain.x_max);
    bounds.setHigh(1, s.domain.y_max);
    space->setBounds(bounds);
    si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(std::make_shared<ZoneValidityChecker>(si, checker));
    si->setMotionValidator(std::make_shared<DubinsMotionValidator>(si, checker));
    si->setup();
    pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(si), goal(si);
    RobustDubinsStateSpace::fromLifted(s.start, start.get());
    RobustDubinsStateSpace::fromLifted(s.goal.state(), goal.get());
    pdef->setStartAndGoalStates(start, goal);
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  }
  std::shared_ptr<DubinsHybridAStar> planner(double step = 0.02) const {
    auto p = std::make_shared<DubinsHybridAStar>(si);
    p->setStep(step);
    p->setProblemDefinition(pdef);
    p->setup();
    return p;
  }
  AnalyticChecker checker;
  ob::SpaceInformationPtr si;
  ob::ProblemDefinitionPtr pdef;
};

std::vector<LiftedState> states(const og::PathGeometric& p) {
  std::vector<LiftedState> out;
  for (std::size_t i = 0; i < p.getStateCount(); ++i) out.push_back(RobustDubinsStateSpace::toLifted(p.getState(i)));
  return out;
}

}  // namespace

TEST(HybridAStar, SolvesSmallAndDenseScenariosWithBothCheckers) {
  const Scenario small = smallScenario();
  const meshes::MeshWorld world(small.zones, small.domain);
  for (const CollisionChecker* checker :
       {static_cast<const CollisionChecker*>(&world), static_cast<const CollisionChecker*>(nullptr)}) {
    const AnalyticChecker analytic(small.zones, small.domain);
    const PlanResult r = planAStar(small, checker != nullptr ? *checker : analytic);
    ASSERT_TRUE(r.solved) << r.message;
    EXPECT_EQ(r.planner, "hybrid-astar");
    EXPECT_TRUE(verifyPath(r.path, small).valid);
    expectExactlyAtGoal(r, small);
    EXPECT_GE(r.length, 1.4312 - 1e-4);  // the obstacle-free Dubins distance
  }
  for (const Scenario& s : {generated(24, 2), generated(24, 4), generated(24, 8), leftEdgeCorridorScenario()}) {
    const PlanResult r = planAStar(s, AnalyticChecker(s.zones, s.domain));
    ASSERT_TRUE(r.solved) << r.message;
    EXPECT_TRUE(verifyPath(r.path, s).valid);
    expectExactlyAtGoal(r, s);
  }
}

TEST(HybridAStar, PathToTheFarCornerOfALargeDomainIsAccepted) {
  // The default zones in a 10^4 LU domain, goal at its far corner (10^4, 10^4, 0): the path
  // was thrown away ("failed the forward re-check of its piece 62 (leaves the domain)")
  // because the re-check re-integrated the merged control sequence from the start: rounding over
  // 14 000 LU moved the last turn, which ends exactly in the corner, past the boundary. The
  // re-check now checks the pieces the planner validated (PlannedPath::pieces).
  Scenario s = defaultScenario();
  s.domain = Domain{0.0, 1e4, 0.0, 1e4};
  s.goal.position = {1e4, 1e4};
  const AnalyticChecker checker(s.zones, s.domain);
  const PlanResult r = planAStar(s, checker);
  ASSERT_TRUE(r.solved) << r.message;
  EXPECT_TRUE(verifyPath(r.path, s).valid);
  expectExactlyAtGoal(r, s);
  // The validated pieces and the control sequence describe the same motion.
  double pieces_length = 0.0;
  for (const auto& p : r.path_pieces) pieces_length += p.length;
  EXPECT_NEAR(pieces_length, r.length, 1e-9);
  EXPECT_TRUE(checkPlannedPath(PlannedPath{r.path, r.path_pieces}, s, checker).empty());
  // The re-integrated control sequence is what the old re-check saw.
  EXPECT_NE(checkPlannedPath(r.path, s, checker).find("leaves the domain"), std::string::npos);
}

TEST(HybridAStar, FreeGoalHeading) {
  for (Scenario s : {smallScenario(), generated(24, 8)}) {
    s.goal.heading.reset();
    const PlanResult r = planAStar(s, AnalyticChecker(s.zones, s.domain));
    ASSERT_TRUE(r.solved) << r.message;
    EXPECT_TRUE(verifyPath(r.path, s).valid);
    expectExactlyAtGoal(r, s);
  }
}

TEST(HybridAStar, BoxedInStartExhaustsTheGrid) {
  Scenario s;
  for (int i = 0; i <= 12; ++i) {
    const double a = i * kPi / 24;
    s.zones.push_back(EngagementZone::cardioid({0.35 * std::cos(a), 0.35 * std::sin(a)}, 0.15, 0.149));
  }
  // One refinement: every level of the default schedule exhausts too, only more slowly.
  const PlanResult r = planAStar(s, AnalyticChecker(s.zones, s.domain), {{"refinements", "1"}});
  EXPECT_FALSE(r.solved);
  // It says that it gave up, not that the budget ran out.
  EXPECT_NE(r.message.find("exhausted"), std::string::npos) << r.message;
  // Through the planner's API: the open list empties long before the iteration bound.
  const HybridProblem problem(s);
  const auto planner = problem.planner();
  planner->setRefinements(1);
  EXPECT_EQ(planner->solve(ob::PlannerTerminationCondition([] { return false; })), ob::PlannerStatus::ABORT);
  EXPECT_GT(planner->expandedNodes(), 0u);
  EXPECT_FALSE(problem.pdef->hasSolution());
}

TEST(HybridAStar, DeterministicAndResumesAcrossCalls) {
  // Scenario 47 is solved on the first grid; scenario 63 of N = 20 with primitives of 0.03 LU
  // only after a refinement (see below): there the slices cross the refinement too.
  const std::vector<std::pair<Scenario, double>> cases{{leftEdgeCorridorScenario(), 0.02},
                                                       {generated(20, 7476548434308481137ull), 0.03}};
  for (const auto& [s, step] : cases) {
    const HybridProblem problem(s);
    const auto once = problem.planner(step);
    ASSERT_EQ(once->solve(ob::PlannerTerminationCondition([] { return false; })), ob::PlannerStatus::EXACT_SOLUTION);
    const std::vector<LiftedState> expected = states(*once->lastSolutionPath());
    const std::uint64_t expanded = once->expandedNodes();
    ASSERT_GT(expanded, 10u);
    // The same search cut into slices of 7 termination checks gives the same path.
    const HybridProblem again(s);
    const auto sliced = again.planner(step);
    ob::PlannerStatus status = ob::PlannerStatus::TIMEOUT;
    int calls = 0;
    while (status == ob::PlannerStatus::TIMEOUT) {
      int checks = 0;
      status = sliced->solve(ob::PlannerTerminationCondition([&] { return ++checks > 7; }));
      ASSERT_LT(++calls, 1000000);
    }
    ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_GT(calls, 1);
    EXPECT_EQ(sliced->expandedNodes(), expanded);
    const std::vector<LiftedState> got = states(*sliced->lastSolutionPath());
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].x, expected[i].x);
      EXPECT_EQ(got[i].y, expected[i].y);
      EXPECT_EQ(got[i].psi, expected[i].psi);
    }
    // Every edge is a checked forward motion.
    const og::PathGeometric& p = *sliced->lastSolutionPath();
    for (std::size_t i = 1; i < p.getStateCount(); ++i) EXPECT_TRUE(again.si->checkMotion(p.getState(i - 1), p.getState(i)));
  }
}

TEST(HybridAStar, PlannerDataIsTheSearchTreeOfValidForwardMotions) {
  // The nodes hold their states by value; the planner data gets one OMPL state per node, so its
  // tree has a vertex per node, one start, and every edge a checked forward motion.
  const HybridProblem problem(smallScenario());
  const auto p = problem.planner();
  ASSERT_EQ(p->solve(ob::PlannerTerminationCondition([] { return false; })), ob::PlannerStatus::EXACT_SOLUTION);
  ob::PlannerData data(problem.si);
  p->getPlannerData(data);
  ASSERT_EQ(data.numStartVertices(), 1u);
  EXPECT_GT(data.numVertices(), p->expandedNodes());
  EXPECT_EQ(data.numEdges() + 1, data.numVertices());
  const LiftedState start = RobustDubinsStateSpace::toLifted(data.getStartVertex(0).getState());
  EXPECT_EQ(start.x, smallScenario().start.x);
  EXPECT_EQ(start.y, smallScenario().start.y);
  std::size_t edges = 0;
  for (unsigned int v = 0; v < data.numVertices(); ++v) {
    std::vector<unsigned int> out;
    data.getEdges(v, out);
    for (const unsigned int w : out) {
      EXPECT_TRUE(problem.si->checkMotion(data.getVertex(v).getState(), data.getVertex(w).getState()));
      ++edges;
    }
  }
  EXPECT_EQ(edges, data.numEdges());
  // A second call (the states are rewritten in place) gives the same tree.
  ob::PlannerData again(problem.si);
  p->getPlannerData(again);
  EXPECT_EQ(again.numVertices(), data.numVertices());
  EXPECT_EQ(again.numEdges(), data.numEdges());
}

TEST(HybridAStar, RefinedGridFindsWhatTheFirstGridPruned) {
  // Monte Carlo scenario 63 of N = 20 (study seed 1): with primitives of 0.03 LU the search
  // prunes the one state per cell that would fit the gaps its paths thread, and exhausts its open
  // list; the refinement (primitives, cells and heading bins 2/3 as large) finds a path.
  const Scenario s = generated(20, 7476548434308481137ull);
  const AnalyticChecker checker(s.zones, s.domain);
  const PlanResult coarse = planAStar(s, checker, {{"step", "0.03"}, {"refinements", "0"}});
  EXPECT_FALSE(coarse.solved);
  const PlanResult refined = planAStar(s, checker, {{"step", "0.03"}});
  ASSERT_TRUE(refined.solved) << refined.message;
  EXPECT_TRUE(verifyPath(refined.path, s).valid);
  expectExactlyAtGoal(refined, s);
}

TEST(HybridAStar, RefinementScheduleFindsTheNarrowPassageTheDefaultGridPrunes) {
  // `ezlift generate --zones 24 --seed 36`: the only way through is a narrow gap between zones.
  // On the default grid (0.02 LU primitives, 0.015 LU cells, 32 headings) one state per cell
  // cuts it off and the search exhausts its open list after ~13k motion checks (0.3 s); before
  // issue 19 the only refinement shortened the primitives alone and gave up there too. The
  // refined levels (finer cells and headings, several states per cell near obstacles) find it.
  const Scenario s = generated(24, 36);
  const AnalyticChecker checker(s.zones, s.domain);
  const PlanResult first_grid = planAStar(s, checker, {{"refinements", "0"}});
  EXPECT_FALSE(first_grid.solved);
  EXPECT_FALSE(first_grid.first_solution_s.has_value());
  const PlanResult refined = planAStar(s, checker);
  ASSERT_TRUE(refined.solved) << refined.message;
  EXPECT_TRUE(verifyPath(refined.path, s).valid);
  EXPECT_TRUE(checkPlannedPath(PlannedPath{refined.path, refined.path_pieces}, s, checker).empty());
  expectExactlyAtGoal(refined, s);
  // The planner stops at its first path: the time it reports is what it spent.
  ASSERT_TRUE(refined.first_solution_s.has_value());
  EXPECT_LE(*refined.first_solution_s, refined.planning_s + 1e-9);
}

TEST(HybridAStar, ShiftedGridsFindWhatTheFirstGridPruned) {
  // Scenario 71 of N = 32 in issue 19's Monte Carlo study (study seed 1), on connect-rrtstar's
  // coarse grid (0.03 LU cells, 0.04 LU primitives, 16 heading bins, no refinement): the first
  // grid is exhausted; the same grid shifted by fractions of a cell and scaled keeps the states
  // that get through.
  const Scenario s = generated(32, 16404741031934408464ull);
  const AnalyticChecker checker(s.zones, s.domain);
  std::vector<PlannerParam> params{{"cell", "0.03"}, {"step", "0.04"}, {"headings", "16"}, {"refinements", "0"},
                                   {"near_obstacle_states", "1"}};
  const PlanResult first_grid = planAStar(s, checker, params);
  EXPECT_FALSE(first_grid.solved);
  params.emplace_back("shifted_grids", "1000");
  const PlanResult r = planAStar(s, checker, params);
  ASSERT_TRUE(r.solved) << r.message;
  EXPECT_TRUE(verifyPath(r.path, s).valid);
  EXPECT_TRUE(checkPlannedPath(PlannedPath{r.path, r.path_pieces}, s, checker).empty());
  expectExactlyAtGoal(r, s);
  // Deterministic: no random numbers.
  const PlanResult again = planAStar(s, checker, params);
  ASSERT_TRUE(again.solved);
  EXPECT_EQ(again.length, r.length);
  // Through the planner's API: every edge a checked forward motion, found on a shifted grid.
  const HybridProblem problem(s);
  const auto planner = problem.planner(0.04);
  planner->setCell(0.03);
  planner->setHeadings(16);
  planner->setRefinements(0);
  planner->setNearObstacleStates(1);
  planner->setShiftedGrids(1000);
  ASSERT_EQ(planner->solve(ob::PlannerTerminationCondition([] { return false; })), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_GE(planner->shiftedGridsSearched(), 1u);
  const og::PathGeometric& p = *planner->lastSolutionPath();
  for (std::size_t i = 1; i < p.getStateCount(); ++i) EXPECT_TRUE(problem.si->checkMotion(p.getState(i - 1), p.getState(i)));
}

TEST(HybridAStar, EveryShiftedGridOfABoxedInStartExhausts) {
  Scenario s;
  for (int i = 0; i <= 12; ++i) {
    const double a = i * kPi / 24;
    s.zones.push_back(EngagementZone::cardioid({0.35 * std::cos(a), 0.35 * std::sin(a)}, 0.15, 0.149));
  }
  const HybridProblem problem(s);
  const auto planner = problem.planner(0.04);
  planner->setRefinements(0);
  planner->setShiftedGrids(5);
  EXPECT_EQ(planner->solve(ob::PlannerTerminationCondition([] { return false; })), ob::PlannerStatus::ABORT);
  EXPECT_EQ(planner->shiftedGridsSearched(), 5u);
  EXPECT_FALSE(problem.pdef->hasSolution());
  // The next call searches afresh, from the unshifted grid.
  EXPECT_EQ(planner->solve(ob::PlannerTerminationCondition([] { return false; })), ob::PlannerStatus::ABORT);
  EXPECT_EQ(planner->shiftedGridsSearched(), 5u);
}

TEST(HybridAStar, Parameters) {
  const Scenario s = generated(24, 4);
  const AnalyticChecker checker(s.zones, s.domain);
  for (const auto& params : std::vector<std::vector<PlannerParam>>{{{"step", "0.02"}, {"cell", "0.01"}},
                                                                   {{"headings", "64"}, {"weight", "1"}},
                                                                   {{"weight", "5"}, {"shot_every", "1"}},
                                                                   {{"refinements", "0"}},
                                                                   {{"near_obstacle_states", "1"}},
                                                                   {{"shifted_grids", "3"}}}) {
    const PlanResult r = planAStar(s, checker, params);
    ASSERT_TRUE(r.solved) << params.front().first << ": " << r.message;
    EXPECT_TRUE(verifyPath(r.path, s).valid) << params.front().first;
    expectExactlyAtGoal(r, s);
  }
  for (const auto& bad : std::vector<PlannerParam>{{"step", "0"},
                                                   {"step", "-0.1"},
                                                   {"cell", "nan"},
                                                   {"headings", "0"},
                                                   {"headings", "4097"},
                                                   {"weight", "0.5"},
                                                   {"weight", "101"},
                                                   {"shot_every", "0"},
                                                   {"refinements", "9"},
                                                   {"near_obstacle_states", "0"},
                                                   {"near_obstacle_states", "17"},
                                                   {"shifted_grids", "1000001"},
                                                   {"shifted_grids", "-1"},
                                                   {"range", "0.3"}}) {
    EXPECT_THROW(planAStar(s, checker, {bad}), InputError) << bad.first << "=" << bad.second;
  }
}
