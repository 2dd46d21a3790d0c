// Monte Carlo trial records (study/monte_carlo_trial.h): budgets read off one run, the JSON
// lines, work units, combined runs. Part of the test_monte_carlo program (tests/CMakeLists.txt).
#include <cstddef>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ezlift/io/input_error.h"
#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/dubins.h"
#include "ezlift/study/monte_carlo_records.h"
#include "ezlift/study/monte_carlo_study.h"
#include "ezlift/study/monte_carlo_trial.h"
#include "study/monte_carlo_test_support.h"

using namespace ezlift;
using namespace ezlift::planner;
using namespace ezlift::study;
using namespace ezlift::study_test;

namespace {

geometry::ControlPath pathThrough(const std::vector<geometry::LiftedState>& states, double radius = 0.1) {
  geometry::ControlPath p;
  p.start = states.front();
  p.turn_radius = radius;
  for (std::size_t i = 1; i < states.size(); ++i) p.append(geometry::shortestDubinsPath(states[i - 1], states[i], radius).pieces());
  return p;
}

}  // namespace

TEST(MonteCarloTrial, BudgetsReadOffOneRunUseTheNewestAcceptedPath) {
  geometry::Scenario s;  // no zones: the unit square, (0,0,0) -> (1,1,0)
  const geometry::AnalyticChecker checker(s.zones, s.domain);
  PlanResult r;
  // A valid detour found at 10 iterations, a shorter but invalid path (ends off the goal) at 50.
  const geometry::ControlPath detour = pathThrough({s.start, {0.5, 0.2, 0.5}, s.goal.state()});
  const geometry::ControlPath invalid = pathThrough({s.start, {0.9, 0.9, 0.0}});
  const geometry::ControlPath best = pathThrough({s.start, s.goal.state()});
  r.cost_history = {{0.01, detour.length(), 10}, {0.02, invalid.length(), 50}};
  r.intermediate_paths = {{detour, detour.pieces()}, {invalid, invalid.pieces()}};
  r.iterations = 300;
  const auto budgets = parseBudgets("5,20,100", BudgetUnit::kIterations);
  int rejected = -1;
  auto out = bestAcceptedByBudget(r, s, checker, budgets, BudgetUnit::kIterations, 100, &rejected);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_FALSE(out[0].solved);  // nothing by 5 iterations
  ASSERT_TRUE(out[1].solved);
  EXPECT_DOUBLE_EQ(*out[1].length, detour.length());
  ASSERT_TRUE(out[2].solved);
  EXPECT_DOUBLE_EQ(*out[2].length, detour.length());  // the invalid newer one is skipped
  EXPECT_EQ(rejected, 1);
  // The run's final, accepted path counts for the run's own budget.
  r.path = best;
  r.solved = true;
  r.cost_history.push_back({0.05, best.length(), 90});
  out = bestAcceptedByBudget(r, s, checker, budgets, BudgetUnit::kIterations, 100);
  EXPECT_DOUBLE_EQ(*out[2].length, best.length());
  EXPECT_LT(best.length(), detour.length());
  // Seconds: the same by time.
  out = bestAcceptedByBudget(r, s, checker, parseBudgets("0.005,0.015,0.1", BudgetUnit::kSeconds), BudgetUnit::kSeconds, 0.1);
  EXPECT_FALSE(out[0].solved);
  EXPECT_DOUBLE_EQ(*out[1].length, detour.length());
  EXPECT_DOUBLE_EQ(*out[2].length, best.length());
  // Budgets above the run's own are not answered.
  out = bestAcceptedByBudget(r, s, checker, parseBudgets("1000", BudgetUnit::kIterations), BudgetUnit::kIterations, 100);
  EXPECT_FALSE(out[0].solved);
}

TEST(MonteCarloTrial, RecordsRoundTripAndBadLinesAreRejected) {
  TrialRecord t;
  t.key = {8, 3, "rrtstar", "mesh"};
  t.scenario_seed = 123;
  t.seed = 45;
  t.budgets = {{"0.1", {false, std::nullopt}}, {"1", {true, 1.5}}};
  t.first_solution_s = 0.5;
  t.checks = 99;
  t.verified = true;
  t.runs = 1;
  const std::string line = trialToJsonLine(t);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  const TrialRecord u = trialFromJsonLine(line, "t");
  EXPECT_EQ(trialToJsonLine(u), line);
  EXPECT_TRUE(u.key == t.key);
  EXPECT_THROW(trialFromJsonLine("{\"zones\": 4}", "t"), InputError);
  std::string bad = line;
  bad.replace(bad.find("\"solved\":true"), 13, "\"solved\":false");  // unsolved with a length
  EXPECT_THROW(trialFromJsonLine(bad, "t"), InputError);
  FilterRecord f;
  f.zones = 4;
  f.feasible = true;
  f.length = 1.6;
  EXPECT_EQ(filterToJsonLine(filterFromJsonLine(filterToJsonLine(f), "f")), filterToJsonLine(f));
  // Work units.
  WorkUnit w{WorkUnit::Kind::kTrial, 8, 2, "prmstar", "analytic", {0, 2}};
  EXPECT_EQ(workUnitToString(workUnitFromString(workUnitToString(w))), "trial 8 2 prmstar analytic 0,2");
  EXPECT_EQ(workUnitToString(workUnitFromString("filter 4 1")), "filter 4 1");
  EXPECT_THROW(workUnitFromString("trial 8 2 rrtstar"), InputError);
  EXPECT_THROW(workUnitFromString("filter 4 1 extra"), InputError);
}

TEST(MonteCarloTrial, CombinedPerBudgetRunsKeepEachBudgetsOwnResult) {
  MonteCarloProtocol p = smallProtocol();
  TrialRecord a, b;
  a.key = b.key = {4, 0, "prmstar", "analytic"};
  a.budgets = {{"100", {true, 1.7}}};
  a.checks = 10;
  a.runs = 1;
  a.first_solution_s = 0.1;
  b.budgets = {{"300", {true, 1.6}}};
  b.checks = 20;
  b.runs = 1;
  b.first_solution_s = 0.2;
  b.verified = true;
  const TrialRecord c = combineRuns(p, {a, b});
  ASSERT_EQ(c.budgets.size(), 2u);
  EXPECT_DOUBLE_EQ(*c.budgets[0].second.length, 1.7);
  EXPECT_DOUBLE_EQ(*c.budgets[1].second.length, 1.6);
  EXPECT_EQ(c.checks, 30u);
  EXPECT_EQ(c.runs, 2);
  EXPECT_DOUBLE_EQ(*c.first_solution_s, 0.2);
  EXPECT_TRUE(c.verified);
}

TEST(MonteCarloTrial, ThreadCountInRecordsAndWorkUnits) {
  TrialRecord t;
  t.key = {4, 1, "rrtconnect", "analytic"};
  t.budgets = {{"100", {false, std::nullopt}}};
  const std::string one = trialToJsonLine(t);
  EXPECT_EQ(one.find("threads"), std::string::npos) << one;  // threads 1: the line of older studies
  EXPECT_EQ(trialFromJsonLine(one, "t").key.threads, 1u);     // older lines read as 1
  t.key.threads = 2;
  const std::string two = trialToJsonLine(t);
  EXPECT_NE(two.find("\"threads\":2"), std::string::npos) << two;
  const TrialRecord u = trialFromJsonLine(two, "t");
  EXPECT_EQ(u.key.threads, 2u);
  EXPECT_EQ(trialToJsonLine(u), two);
  for (const char* bad : {"1", "0", "-2", "257", "2.5", "\"2\"", "null"}) {
    std::string b = two;
    b.replace(b.find("\"threads\":2"), 11, std::string("\"threads\":") + bad);
    try {
      trialFromJsonLine(b, "t");
      FAIL() << "accepted threads " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "threads") << bad;
    }
  }
  // The record must carry one of the protocol's thread counts.
  MonteCarloProtocol p = smallProtocol();
  p.planners = {"rrtconnect"};
  TrialRecord r = validTrial(p, 4, 0, "rrtconnect", true);
  EXPECT_NO_THROW(checkTrialRecord(p, Shard{}, r, "t"));
  r.key.threads = 2;
  EXPECT_THROW(checkTrialRecord(p, Shard{}, r, "t"), InputError);
  p.threads = {1, 2};
  EXPECT_NO_THROW(checkTrialRecord(p, Shard{}, r, "t"));
  // Work units carry the count (" tK" only when K != 1) and the worker refuses one not in the protocol.
  WorkUnit w{WorkUnit::Kind::kTrial, 4, 0, "rrtconnect", "analytic", {}, 2};
  EXPECT_EQ(workUnitToString(w), "trial 4 0 rrtconnect analytic all t2");
  EXPECT_EQ(workUnitFromString("trial 4 0 rrtconnect analytic all t2").threads, 2u);
  EXPECT_EQ(workUnitFromString("trial 4 0 rrtconnect analytic all").threads, 1u);
  for (const char* bad : {"t1", "t", "2", "tx", "t99999"}) {
    EXPECT_THROW(workUnitFromString(std::string("trial 4 0 rrtconnect analytic all ") + bad), InputError) << bad;
  }
  MonteCarloProtocol q = p;
  q.threads = {1};
  EXPECT_THROW(runWorkUnit(q, w), InputError);
  // studyPlanOptions passes the count to planPath.
  EXPECT_EQ(studyPlanOptions(p, parsePlannerVariant("rrtconnect"), 100, 7, 2).threads, 2u);
  EXPECT_EQ(studyPlanOptions(p, parsePlannerVariant("rrtconnect"), 100, 7).threads, 1u);
}
