// Planning end to end with the real OMPL and both checkers; every result passes the verifier.
#include <algorithm>
#include <cmath>
#include <limits>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/geometry/scenario_generator.h"
#include "ezlift/meshes/mesh_world.h"
#include "ezlift/planner/path_io.h"
#include "ezlift/planner/path_record_check.h"
#include "ezlift/planner/plan.h"

using namespace ezlift;
using namespace ezlift::geometry;
using namespace ezlift::planner;

namespace {

// Planning budgets (s an anytime planner runs) are multiplied by this in sanitizer builds
// (tests/CMakeLists.txt).
constexpr double kBudgetScale = EZLIFT_TEST_BUDGET_SCALE;
// Wall-clock upper bounds (planners that stop at their first solution) by this one.
constexpr double kTimeScale = EZLIFT_TEST_TIME_SCALE;

Scenario smallScenario() {
  Scenario s;
  s.zones = {EngagementZone::cardioid({0.5, 0.5}, 0.15), EngagementZone::cardioid({0.3, 0.7}, 0.15),
             EngagementZone::cardioid({0.7, 0.3}, 0.15)};
  return s;
}

}  // namespace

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

TEST(Verifier, RejectsHandMadeBadPaths) {
  const Scenario s = smallScenario();
  ControlPath straight;  // (0,0,0) straight: along the bottom edge, misses the goal
  straight.turn_radius = 0.1;
  straight.append(Turn::Straight, 1.0);
  auto r = verifyPath(straight, s);
  EXPECT_FALSE(r.valid);
  ASSERT_FALSE(r.problems.empty());
  EXPECT_NE(r.problems.front().find("goal"), std::string::npos);

  ControlPath out = straight;  // a right turn leaves the domain at once
  out.segments = {{Turn::Right, 0.1}};
  r = verifyPath(out, s);
  EXPECT_FALSE(r.valid);
  bool domain = false;
  for (const auto& p : r.problems) domain |= p.find("leaves the domain") != std::string::npos;
  EXPECT_TRUE(domain);

  // Through the middle zone: the diagonal from a state in the middle.
  Scenario through = s;
  through.start = {0.2, 0.2, kPi / 4};
  ControlPath diag;
  diag.start = through.start;
  diag.turn_radius = 0.1;
  diag.append(Turn::Straight, std::sqrt(2.0) * 0.8);
  through.goal.position = {1.0, 1.0};
  through.goal.heading = kPi / 4;
  r = verifyPath(diag, through);
  EXPECT_FALSE(r.valid);
  bool zone = false;
  for (const auto& p : r.problems) zone |= p.find("enters zone 0") != std::string::npos;
  EXPECT_TRUE(zone);
  // Turning tighter than the vehicle can.
  ControlPath tight = diag;
  tight.turn_radius = 0.05;
  EXPECT_FALSE(verifyPath(tight, through).valid);
}

TEST(PathIo, RoundTripAndStrictness) {
  const Scenario s = smallScenario();
  const AnalyticChecker checker(s.zones, s.domain);
  PlanOptions opt;
  opt.time_budget_s = 0.2 * kBudgetScale;
  const PlanResult r = planPath(s, checker, opt);
  ASSERT_TRUE(r.solved);
  const PathRecord rec = makePathRecord(r, s, opt);
  const PathRecord back = parsePathRecord(pathRecordToJson(rec), "mem");
  ASSERT_EQ(back.path.segments.size(), rec.path.segments.size());
  for (std::size_t i = 0; i < rec.path.segments.size(); ++i) {
    EXPECT_EQ(back.path.segments[i].length, rec.path.segments[i].length);
    EXPECT_EQ(back.path.segments[i].turn, rec.path.segments[i].turn);
  }
  EXPECT_TRUE(verifyPath(back.path, s).valid);
  EXPECT_THROW(parsePathRecord("{}", "mem"), InputError);
  EXPECT_THROW(parsePathRecord("{\"status\":\"solved\",\"start\":[0,0,0],\"turn_radius\":0.1,\"segments\":[{\"turn\":\"X\",\"length\":1}]}", "mem"), InputError);
  EXPECT_THROW(parsePathRecord("{\"status\":\"solved\",\"start\":[0,0,0],\"turn_radius\":0.1,\"segments\":[],\"bogus\":1}", "mem"), InputError);
  EXPECT_THROW(parsePathRecord("not json", "mem"), InputError);
  // "threads" only for a plan of several searches (PlanResult::threads), read back as written.
  EXPECT_FALSE(rec.threads.has_value());
  EXPECT_EQ(pathRecordToJson(rec).find("threads"), std::string::npos);
  PathRecord several = rec;
  several.threads = 2;
  EXPECT_EQ(parsePathRecord(pathRecordToJson(several), "mem").threads, std::optional<std::uint64_t>(2));
  for (const char* bad : {"1", "257", "-2", "2.5"}) {
    EXPECT_THROW(parsePathRecord(std::string("{\"status\":\"solved\",\"start\":[0,0,0],\"turn_radius\":0.1,\"segments\":[],"
                                             "\"threads\":") + bad + "}", "mem"),
                 InputError) << bad;
  }
  // A duplicate key is refused (nlohmann alone would keep the last value silently).
  try {
    parsePathRecord("{\"status\":\"solved\",\"start\":[0,0,0],\"turn_radius\":0.1,\"turn_radius\":0.2,\"segments\":[]}",
                    "mem");
    FAIL() << "duplicate key accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "turn_radius");
    EXPECT_NE(std::string(e.reason()).find("duplicate key"), std::string::npos);
  }
}

// The verifier checks each piece against the zones of the analytic checker's grid near it: the
// same verdict and the same problems as checking every zone (brute force, below) on random paths
// through a dense field, including pieces that leave the domain.
TEST(Verifier, BroadphaseAgreesWithEveryZone) {
  GeneratorOptions g;
  g.zones = 300;
  g.seed = 7;
  g.r_max = 0.05;
  const Scenario s = generateScenario(g);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  VerificationOptions opt;
  opt.max_problems = 100000;
  int with_hits = 0;
  for (int trial = 0; trial < 40; ++trial) {
    ControlPath path;
    path.start = s.start;
    path.turn_radius = s.vehicle.turn_radius;
    for (int k = 0; k < 12; ++k) path.segments.push_back({static_cast<Turn>(std::min(2, static_cast<int>(u(rng) * 3))), 0.3 * u(rng)});
    const VerificationReport fast = verifyPath(path, s, opt);
    // Brute force: every zone against every piece, up to where the piece leaves the domain.
    Domain domain = s.domain;
    domain.x_min -= opt.domain_tolerance;
    domain.x_max += opt.domain_tolerance;
    domain.y_min -= opt.domain_tolerance;
    domain.y_max += opt.domain_tolerance;
    std::size_t zone_hits = 0;
    for (const MotionPiece& p : path.pieces()) {
      MotionPiece inside = p;
      const double exit = firstDomainExitArcLength(p, domain, 0.0);
      if (exit >= 0.0) inside.length = exit;
      for (const auto& z : s.zones) zone_hits += firstThreatArcLength(inside, z, opt.check) >= 0.0 ? 1 : 0;
    }
    std::size_t fast_zone_hits = 0;
    for (const auto& p : fast.problems) fast_zone_hits += p.find("enters zone") != std::string::npos ? 1 : 0;
    EXPECT_EQ(fast_zone_hits, zone_hits) << "trial " << trial;
    with_hits += zone_hits > 0 ? 1 : 0;
  }
  EXPECT_GT(with_hits, 10);  // the comparison saw hits
}

TEST(Verifier, CapsTheProblemListAndCountsEveryProblem) {
  Scenario s;
  s.domain = {0.0, 1.0, -0.5, 0.5};
  s.start = {0.0, 0.0, 0.0};
  s.goal.position = {1.0, 0.0};
  s.goal.heading = 0.0;
  s.zones = {EngagementZone::cardioid({0.5, 0.0}, 0.3)};
  ControlPath path;
  path.turn_radius = 0.1;
  for (int k = 0; k < 1000; ++k) path.segments.push_back({Turn::Straight, 1e-3});
  const VerificationReport r = verifyPath(path, s);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.problems.size(), VerificationOptions{}.max_problems);
  EXPECT_GT(r.problem_count, 300u);
}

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

TEST(ControlPathSampling, StatesAtWalksTheSegmentsLikeStateAt) {
  ControlPath path;
  path.start = {0.1, 0.2, 0.3};
  path.turn_radius = 0.1;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 500; ++k) path.segments.push_back({static_cast<Turn>(k % 3), 0.01 * u(rng)});
  std::vector<double> s;
  for (int k = 0; k <= 2000; ++k) s.push_back(path.length() * k / 2000.0);
  s.push_back(path.length() * 2.0);  // clamped to the end
  for (int k = 0; k < 200; ++k) s.push_back(path.length() * u(rng));  // out of order
  s.push_back(-1.0);                                                   // clamped to the start
  const std::vector<LiftedState> states = path.statesAt(s);
  ASSERT_EQ(states.size(), s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const LiftedState e = path.stateAt(s[i]);
    EXPECT_NEAR(states[i].x, e.x, 1e-12) << i;
    EXPECT_NEAR(states[i].y, e.y, 1e-12) << i;
    EXPECT_NEAR(states[i].psi, e.psi, 1e-10) << i;
  }
  EXPECT_EQ(path.sampleCount(0.004), path.sample(0.004).size());
  ControlPath huge;
  huge.segments = {{Turn::Left, 1e15}};
  EXPECT_GT(huge.sampleCount(0.004), kMaxPathSamples);
  huge.segments = {{Turn::Left, 1e308}, {Turn::Left, 1e308}};
  EXPECT_EQ(huge.sampleCount(1e-300), std::numeric_limits<std::size_t>::max());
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

void expectExactlyAtGoal(const PlanResult& r, const Scenario& s) {
  const LiftedState e = r.path.end();
  EXPECT_NEAR(e.x, s.goal.position.x(), 1e-9);
  EXPECT_NEAR(e.y, s.goal.position.y(), 1e-9);
  if (s.goal.heading) {
    EXPECT_NEAR(std::abs(angleDifference(e.psi, *s.goal.heading)), 0.0, 1e-9);
  }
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
  for (const char* restarts : {"0", "3", "16"}) {  // with and without perturbation (below)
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
