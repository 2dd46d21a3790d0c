// ProblemSetup (problem_setup.h): what it builds from a scenario, its errors, that the planners
// it makes are configured from it alone (the neighbour grid of its own domain), and that two
// setups on two threads are independent: the same results concurrently as sequentially.
// (Part of the test_concurrency program: also run under ThreadSanitizer.)
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include "dubins_nearest_neighbors.h"
#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/planner/plan.h"
#include "ezlift/planner/plan_option_names.h"
#include "ezlift/planner/problem_setup.h"

using namespace ezlift;
using namespace ezlift::geometry;
using planner::ProblemSetup;

namespace {

namespace ob = ompl::base;

// A domain far from the unit square (x in [-2, 3], y in [0, 1.5], R = 0.25, three zone models),
// with endpoints that can be joined (the example file's start and goal head out of the domain).
Scenario rectangularDomain() {
  Scenario s = loadScenario(std::string(EZLIFT_TEST_DATA_DIR) + "/example_rectangular_domain.json");
  s.start = {-1.8, 0.2, 0.0};
  s.goal.position = {2.5, 1.0};
  s.goal.heading = 0.0;
  return s;
}

// Bit-for-bit equal state sequences.
bool sameStates(const std::vector<LiftedState>& a, const std::vector<LiftedState>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(LiftedState)) == 0);
}

bool sameSegments(const ControlPath& a, const ControlPath& b) {
  if (a.segments.size() != b.segments.size()) return false;
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    if (a.segments[i].turn != b.segments[i].turn || a.segments[i].length != b.segments[i].length) return false;
  }
  return true;
}

// What one deterministic solve on a fresh setup gives: ezlift's hybrid A* (no random numbers)
// made by the setup, bounded by termination checks.
struct SetupRun {
  bool solved = false;
  std::vector<LiftedState> states;
  std::uint64_t state_checks = 0, motion_checks = 0;
};

SetupRun solveOnSetup(const Scenario& scenario) {
  const AnalyticChecker checker(scenario.zones, scenario.domain);
  ProblemSetup setup(scenario, checker);
  const ob::PlannerPtr planner = setup.makePlanner("hybrid-astar");
  planner->setup();
  std::uint64_t checks = 0;
  const ob::PlannerStatus status = planner->solve(ob::PlannerTerminationCondition([&] { return ++checks > 4000; }));
  SetupRun run;
  run.solved = status == ob::PlannerStatus::EXACT_SOLUTION && setup.problemDefinition()->hasExactSolution();
  if (run.solved) {
    for (const ob::State* s : setup.problemDefinition()->getSolutionPath()->as<ompl::geometric::PathGeometric>()->getStates()) {
      run.states.push_back(planner::RobustDubinsStateSpace::toLifted(s));
    }
  }
  run.state_checks = setup.counters().states.load();
  run.motion_checks = setup.counters().motions.load();
  return run;
}

planner::PlanResult planHybrid(const Scenario& scenario) {
  const AnalyticChecker checker(scenario.zones, scenario.domain);
  planner::PlanOptions opt;
  opt.planner = "hybrid-astar";
  opt.iterations = 4000;
  return planner::planPath(scenario, checker, opt);
}

}  // namespace

TEST(ProblemSetup, BuildsTheScenariosProblem) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const Scenario s = rectangularDomain();
  const AnalyticChecker checker(s.zones, s.domain);
  ProblemSetup setup(s, checker);
  EXPECT_EQ(setup.stateSpace()->turnRadius(), s.vehicle.turn_radius);
  const ob::RealVectorBounds& b = setup.stateSpace()->getBounds();
  EXPECT_EQ(b.low[0], s.domain.x_min);
  EXPECT_EQ(b.high[0], s.domain.x_max);
  EXPECT_EQ(b.low[1], s.domain.y_min);
  EXPECT_EQ(b.high[1], s.domain.y_max);
  EXPECT_TRUE(setup.spaceInformation()->isSetup());
  const auto& pdef = *setup.problemDefinition();
  ASSERT_EQ(pdef.getStartStateCount(), 1u);
  EXPECT_EQ(planner::RobustDubinsStateSpace::toLifted(pdef.getStartState(0)).x, s.start.x);
  const auto* goal = dynamic_cast<const ob::GoalState*>(pdef.getGoal().get());
  ASSERT_NE(goal, nullptr);  // a goal heading: exactly that state
  EXPECT_EQ(planner::RobustDubinsStateSpace::toLifted(goal->getState()).psi, s.goal.state().psi);
  EXPECT_TRUE(setup.goalHasValidState());
  EXPECT_TRUE(pdef.hasOptimizationObjective());
  // Its validity checker is `checker`'s, counted.
  ob::ScopedState<> inside(setup.stateSpace());
  planner::RobustDubinsStateSpace::fromLifted({s.zones[0].center().x(), s.zones[0].center().y(), 0.0}, inside.get());
  EXPECT_FALSE(setup.spaceInformation()->isValid(inside.get()));
  EXPECT_EQ(setup.counters().states.load(), 1u);

  Scenario free_heading = s;
  free_heading.goal.heading.reset();
  ProblemSetup free_setup(free_heading, checker);
  EXPECT_EQ(dynamic_cast<const ob::GoalState*>(free_setup.problemDefinition()->getGoal().get()), nullptr);
  EXPECT_TRUE(free_setup.goalHasValidState());
}

TEST(ProblemSetup, RefusesBadScenariosWithOneLineErrors) {
  Scenario s = defaultScenario();
  s.start = {s.zones[0].center().x(), s.zones[0].center().y(), 0.0};
  const AnalyticChecker checker(s.zones, s.domain);
  try {
    ProblemSetup setup(s, checker);
    FAIL() << "a start inside a zone was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "<scenario>: start: the start state lies inside engagement zone 0");
  }
  Scenario bad = defaultScenario();
  bad.vehicle.turn_radius = -1.0;
  EXPECT_THROW(ProblemSetup(bad, AnalyticChecker(bad.zones, bad.domain)), InputError);
}

// planPath's option errors name PlanOptions' fields (the command line maps them to its flags).
TEST(ProblemSetup, PlanPathErrorsNameLibraryParameters) {
  const Scenario s = defaultScenario();
  const AnalyticChecker checker(s.zones, s.domain);
  const auto field = [&](const planner::PlanOptions& opt) {
    try {
      planner::planPath(s, checker, opt);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(none)");
  };
  planner::PlanOptions opt;
  opt.iterations = 10;
  opt.planner = "no-such-planner";
  EXPECT_EQ(field(opt), "PlanOptions::planner");
  opt.planner = "rrtstar";
  opt.params = {{"no_such_param", "1"}};
  EXPECT_EQ(field(opt), "PlanOptions::params");
  opt.params.clear();
  opt.iterations = 0;
  EXPECT_EQ(field(opt), "PlanOptions::iterations");
  opt.iterations.reset();
  opt.time_budget_s = -1.0;
  EXPECT_EQ(field(opt), "PlanOptions::time_budget_s");
}

// planPathWithOptionNames: a mapped field takes the caller's name (same file and reason); an
// unmapped one, and the scenario's errors, pass through unchanged.
TEST(ProblemSetup, PlanPathWithOptionNamesRenamesMappedFieldsOnly) {
  const Scenario s = defaultScenario();
  const AnalyticChecker checker(s.zones, s.domain);
  const planner::PlanOptionNames names = {{"PlanOptions::planner", "--planner"}, {"PlanOptions::params", "params"}};
  const auto error = [&](const Scenario& scenario, const planner::PlanOptions& opt) {
    try {
      planner::planPathWithOptionNames(scenario, checker, opt, names);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(none)");
  };
  const auto library = [&](const Scenario& scenario, const planner::PlanOptions& opt) {
    try {
      planner::planPath(scenario, checker, opt);
    } catch (const InputError& e) {
      return e;
    }
    return InputError("", "", "");
  };
  planner::PlanOptions opt;
  opt.iterations = 10;
  opt.planner = "no-such-planner";
  const InputError planner_error = library(s, opt);
  EXPECT_EQ(error(s, opt), planner_error.file() + ": --planner: " + planner_error.reason());
  opt.planner = "rrtstar";
  opt.params = {{"no_such_param", "1"}};
  const InputError param_error = library(s, opt);
  EXPECT_EQ(error(s, opt), param_error.file() + ": params: " + param_error.reason());
  opt.params.clear();
  opt.iterations = 0;
  EXPECT_EQ(error(s, opt), std::string(library(s, opt).what()));  // not in the map
  EXPECT_NE(error(s, opt).find("PlanOptions::iterations"), std::string::npos);
  opt.iterations = 10;
  Scenario inside = s;
  inside.start.x = inside.zones.at(0).center().x();
  inside.start.y = inside.zones.at(0).center().y();
  EXPECT_EQ(error(inside, opt), std::string(library(inside, opt).what()));
  EXPECT_NE(error(inside, opt), "(none)");
}

// The planners' exact neighbour structures take the grid of the setup's own domain (a planner
// made outside planPath used to get whatever grid its thread last set: answers still exact, as
// clamping to another grid only weakens its pruning, but every node of a larger domain in its edge
// cells), and their answers equal an exhaustive scan on a domain far from the unit square.
TEST(ProblemSetup, NeighbourGridIsTheSetupsDomain) {
  const Scenario s = rectangularDomain();
  const AnalyticChecker checker(s.zones, s.domain);
  ProblemSetup setup(s, checker);
  const auto grid = planner::neighborGridFor(*setup.spaceInformation());
  ASSERT_TRUE(grid);
  EXPECT_EQ(grid->x_min, s.domain.x_min);
  EXPECT_EQ(grid->x_max, s.domain.x_max);
  EXPECT_EQ(grid->y_min, s.domain.y_min);
  EXPECT_EQ(grid->y_max, s.domain.y_max);
  EXPECT_EQ(grid->cell, std::max(s.domain.width(), s.domain.height()) / 24.0);

  struct Motion {
    ob::State* state = nullptr;
  };
  const ob::SpaceInformationPtr& si = setup.spaceInformation();
  const double turn_radius = planner::RobustDubinsStateSpace::of(si, "test").turnRadius();
  // Each way round (the goal tree's distance is query → element), with every distance solved in
  // full or cut off at the query's bound (setDubinsDistance).
  for (const bool reversed : {false, true}) {
    for (const bool cut_off : {false, true}) {
      SCOPED_TRACE(std::string(reversed ? "reversed" : "forward") + (cut_off ? ", cut off" : ", solved in full"));
      const auto d = [&](const Motion* a, const Motion* b) {
        return reversed ? si->distance(b->state, a->state) : si->distance(a->state, b->state);
      };
      planner::ExactDubinsNearestNeighbors<Motion*> nn(*grid);
      nn.setDistanceFunction(d);
      if (cut_off) nn.setDubinsDistance(turn_radius, reversed);
      std::mt19937 rng(3);
      std::uniform_real_distribution<double> x(s.domain.x_min, s.domain.x_max), y(s.domain.y_min, s.domain.y_max),
          psi(-3.14, 3.14);
      std::vector<Motion> motions(400);
      for (auto& m : motions) {
        m.state = si->allocState();
        planner::RobustDubinsStateSpace::fromLifted({x(rng), y(rng), psi(rng)}, m.state);
        nn.add(&m);
      }
      for (int q = 0; q < 60; ++q) {
        Motion query;
        query.state = si->allocState();
        planner::RobustDubinsStateSpace::fromLifted({x(rng), y(rng), psi(rng)}, query.state);
        // Exhaustive: the one-way nearest (distFun(element, query)), the 8 nearest by the two-way
        // distance, and those within the 8th's.
        double best = INFINITY;
        std::vector<double> two_way;
        for (auto& m : motions) {
          best = std::min(best, d(&m, &query));
          two_way.push_back(std::min(d(&m, &query), d(&query, &m)));
        }
        std::sort(two_way.begin(), two_way.end());
        EXPECT_EQ(d(nn.nearest(&query), &query), best) << "query " << q;
        std::vector<Motion*> k;
        nn.nearestK(&query, 8, k);
        ASSERT_EQ(k.size(), 8u);
        for (std::size_t i = 0; i < k.size(); ++i) {
          EXPECT_EQ(std::min(d(k[i], &query), d(&query, k[i])), two_way[i]) << "query " << q << ", neighbour " << i;
        }
        std::vector<Motion*> r;
        nn.nearestR(&query, two_way[7], r);
        const auto within = static_cast<std::size_t>(std::upper_bound(two_way.begin(), two_way.end(), two_way[7]) - two_way.begin());
        EXPECT_EQ(r.size(), within) << "query " << q;
        si->freeState(query.state);
      }
      for (auto& m : motions) si->freeState(m.state);
    }
  }
}

// Planners made by the setup outside planPath solve on that domain, and the path passes the
// verifier.
TEST(ProblemSetup, MadePlannersSolveItsProblem) {
  const Scenario s = rectangularDomain();
  for (const char* name : {"rrtconnect", "connect-rrtstar", "rrtstar"}) {
    const AnalyticChecker checker(s.zones, s.domain);
    ProblemSetup setup(s, checker);
    const ob::PlannerPtr planner = setup.makePlanner(name);
    planner->setup();
    std::uint64_t checks = 0;
    planner->solve(ob::PlannerTerminationCondition([&] { return ++checks > 3000; }));
    ASSERT_TRUE(setup.problemDefinition()->hasExactSolution()) << name;
    const auto* path = setup.problemDefinition()->getSolutionPath()->as<ompl::geometric::PathGeometric>();
    ControlPath controls;
    controls.start = s.start;
    controls.turn_radius = s.vehicle.turn_radius;
    for (std::size_t i = 1; i < path->getStateCount(); ++i) {
      controls.append(setup.stateSpace()->path(path->getState(i - 1), path->getState(i)).pieces());
    }
    EXPECT_TRUE(verifyPath(controls, s).valid) << name;
  }
}

// Two setups (and two plans) on two threads, on different scenarios, give exactly what they
// give one after the other. (Deterministic planner: OMPL's random seeds are process-wide.)
TEST(ProblemSetup, TwoSetupsOnTwoThreadsAreIndependent) {
  const std::vector<Scenario> scenarios = {defaultScenario(), rectangularDomain()};
  std::vector<SetupRun> sequential;
  std::vector<planner::PlanResult> sequential_plans;
  for (const auto& s : scenarios) {
    sequential.push_back(solveOnSetup(s));
    sequential_plans.push_back(planHybrid(s));
  }
  std::vector<SetupRun> concurrent(scenarios.size());
  std::vector<planner::PlanResult> concurrent_plans(scenarios.size());
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    threads.emplace_back([&, i] {
      concurrent[i] = solveOnSetup(scenarios[i]);
      concurrent_plans[i] = planHybrid(scenarios[i]);
    });
  }
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    ASSERT_TRUE(sequential[i].solved) << "scenario " << i;
    EXPECT_TRUE(concurrent[i].solved) << "scenario " << i;
    EXPECT_TRUE(sameStates(sequential[i].states, concurrent[i].states)) << "scenario " << i;
    EXPECT_EQ(sequential[i].state_checks, concurrent[i].state_checks) << "scenario " << i;
    EXPECT_EQ(sequential[i].motion_checks, concurrent[i].motion_checks) << "scenario " << i;
    const planner::PlanResult& a = sequential_plans[i];
    const planner::PlanResult& b = concurrent_plans[i];
    ASSERT_TRUE(a.solved) << a.message;
    EXPECT_TRUE(b.solved) << b.message;
    EXPECT_TRUE(sameSegments(a.path, b.path)) << "scenario " << i;
    EXPECT_EQ(a.length, b.length) << "scenario " << i;
    EXPECT_EQ(a.state_checks, b.state_checks) << "scenario " << i;
    EXPECT_EQ(a.motion_checks, b.motion_checks) << "scenario " << i;
  }
  EXPECT_NE(sequential[0].states.back().x, sequential[1].states.back().x);  // two different problems
}
