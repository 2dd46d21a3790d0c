// The study summary (study/monte_carlo_summary.h): statistics recomputed by hand, table, CSV,
// OMPL logs. Part of the test_monte_carlo program (tests/CMakeLists.txt).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ezlift/study/monte_carlo_summary.h"
#include "ezlift/study/monte_carlo_trial.h"
#include "study/monte_carlo_test_support.h"

using namespace ezlift;
using namespace ezlift::planner;
using namespace ezlift::study;
using namespace ezlift::study_test;

TEST(MonteCarloSummary, StatisticsRecomputedByHand) {
  EXPECT_NEAR(studentT975(1), 12.7062, 1e-4);
  EXPECT_NEAR(studentT975(2), 4.3027, 1e-4);
  EXPECT_NEAR(studentT975(30), 2.0423, 1e-4);
  EXPECT_NEAR(studentT975(40), 2.0211, 1e-4);
  EXPECT_NEAR(studentT975(120), 1.9799, 1e-4);
  EXPECT_NEAR(studentT975(100000), 1.95998, 1e-4);

  MonteCarloProtocol p;
  p.zones = {4};
  p.scenarios = 5;
  p.budgets = parseBudgets("1,0.5", BudgetUnit::kSeconds);  // listed out of order
  p.planners = {"rrtstar"};
  p.checkers = {"analytic"};
  // Five scenarios: four feasible (lengths at 0.5 s: 1.5, 1.6, 1.7, unsolved; at 1 s: 1.5, 1.5,
  // 1.6, 1.8), one infeasible.
  const char* lines[] = {
      R"({"zones":4,"scenario":0,"scenario_seed":1,"seed":1,"planner":"rrtstar","checker":"analytic","feasible":true,"planned":true,"budgets":{"1":{"solved":true,"length":1.5},"0.5":{"solved":true,"length":1.5}},"first_solution_s":0.1,"first_solution_iterations":null,"checks":1000,"verified":true,"rejected_paths":0,"planning_s":1,"runs":1,"reference_length":null,"message":"","error":""})",
      R"({"zones":4,"scenario":1,"scenario_seed":1,"seed":1,"planner":"rrtstar","checker":"analytic","feasible":true,"planned":true,"budgets":{"1":{"solved":true,"length":1.5},"0.5":{"solved":true,"length":1.6}},"first_solution_s":0.2,"first_solution_iterations":null,"checks":2000,"verified":true,"rejected_paths":0,"planning_s":1,"runs":1,"reference_length":null,"message":"","error":""})",
      R"({"zones":4,"scenario":2,"scenario_seed":1,"seed":1,"planner":"rrtstar","checker":"analytic","feasible":true,"planned":true,"budgets":{"1":{"solved":true,"length":1.6},"0.5":{"solved":true,"length":1.7}},"first_solution_s":0.3,"first_solution_iterations":null,"checks":3000,"verified":true,"rejected_paths":0,"planning_s":1,"runs":1,"reference_length":null,"message":"","error":""})",
      R"({"zones":4,"scenario":3,"scenario_seed":1,"seed":1,"planner":"rrtstar","checker":"analytic","feasible":true,"planned":true,"budgets":{"1":{"solved":true,"length":1.8},"0.5":{"solved":false,"length":null}},"first_solution_s":0.6,"first_solution_iterations":null,"checks":6000,"verified":true,"rejected_paths":0,"planning_s":1,"runs":1,"reference_length":null,"message":"","error":""})",
      R"({"zones":4,"scenario":4,"scenario_seed":1,"seed":1,"planner":"rrtstar","checker":"analytic","feasible":false,"planned":false,"budgets":{"1":{"solved":false,"length":null},"0.5":{"solved":false,"length":null}},"first_solution_s":null,"first_solution_iterations":null,"checks":0,"verified":false,"rejected_paths":0,"planning_s":0,"runs":0,"reference_length":null,"message":"","error":""})",
  };
  std::vector<TrialRecord> trials;
  for (const char* l : lines) trials.push_back(trialFromJsonLine(l, "fixture"));
  std::vector<FilterRecord> filters(5);
  for (int k = 0; k < 5; ++k) {
    filters[k].zones = 4;
    filters[k].scenario = k;
    filters[k].feasible = k != 4;
  }
  const StudySummary s = summarizeStudy(p, trials, filters);
  ASSERT_EQ(s.rows.size(), 2u);
  EXPECT_EQ(s.per_zone_count[0].scenarios_decided, 5u);
  EXPECT_EQ(s.per_zone_count[0].infeasible, 1u);
  const SummaryRow& half = s.rows[0];  // sorted by value: 0.5 first
  EXPECT_EQ(half.budget.key, "0.5");
  EXPECT_EQ(half.feasible, 4u);
  EXPECT_EQ(half.solved, 3u);
  EXPECT_DOUBLE_EQ(*half.success_rate, 0.75);
  EXPECT_NEAR(*half.mean_length, 1.6, 1e-12);
  EXPECT_NEAR(*half.sd_length, 0.1, 1e-12);                               // sqrt((0.01 + 0 + 0.01) / 2)
  EXPECT_NEAR(*half.ci95_half_width, 4.3027 * 0.1 / std::sqrt(3.0), 1e-6);  // = 0.248417
  const SummaryRow& one = s.rows[1];
  EXPECT_EQ(one.solved, 4u);
  EXPECT_DOUBLE_EQ(*one.success_rate, 1.0);
  EXPECT_NEAR(*one.mean_length, 1.6, 1e-12);                      // (1.5 + 1.5 + 1.6 + 1.8) / 4
  EXPECT_NEAR(*one.sd_length, std::sqrt(0.06 / 3.0), 1e-12);      // deviations -.1 -.1 0 .2
  EXPECT_NEAR(*one.ci95_half_width, 3.1824 * std::sqrt(0.02) / 2.0, 1e-6);
  EXPECT_NEAR(*one.mean_first_solution_s, 0.3, 1e-12);            // (0.1 + 0.2 + 0.3 + 0.6) / 4
  EXPECT_NEAR(*one.checks_per_second, 3000.0, 1e-9);             // (1000 + 2000 + 3000 + 6000) / 4 s
  // The tail: first paths 0.1, 0.2, 0.3, 0.6 s at nearest rank (p50 = 2nd, p99 = 4th).
  for (const SummaryRow* r : {&half, &one}) {
    EXPECT_DOUBLE_EQ(*r->first_solution_p50_s, 0.2);
    EXPECT_DOUBLE_EQ(*r->first_solution_p99_s, 0.6);
    EXPECT_DOUBLE_EQ(*r->first_solution_max_s, 0.6);
  }
  // Against each scenario's best length anywhere (1.5, 1.5, 1.6, 1.8): at 0.5 s 0, 1.6/1.5 − 1,
  // 1.7/1.6 − 1; at 1 s every length is its scenario's best.
  EXPECT_NEAR(*half.mean_excess_over_best, (0.0 + 1.6 / 1.5 - 1.0 + 1.7 / 1.6 - 1.0) / 3.0, 1e-12);
  EXPECT_NEAR(*one.mean_excess_over_best, 0.0, 1e-12);
  ASSERT_EQ(s.slowest.size(), 4u);  // the feasible trials, latest first path first
  EXPECT_EQ(s.slowest[0].scenario, 3);
  EXPECT_DOUBLE_EQ(*s.slowest[0].first_solution_s, 0.6);
  EXPECT_EQ(s.slowest[3].scenario, 0);
  {
    // A feasible trial without a first path: p99 and max are infinite, and it leads the tail.
    std::vector<TrialRecord> none = trials;
    none[1].first_solution_s.reset();
    const StudySummary t = summarizeStudy(p, none, filters);
    EXPECT_DOUBLE_EQ(*t.rows[0].first_solution_p50_s, 0.3);  // 0.1, 0.3, 0.6, inf
    EXPECT_TRUE(std::isinf(*t.rows[0].first_solution_p99_s));
    EXPECT_EQ(t.slowest[0].scenario, 1);
    EXPECT_FALSE(t.slowest[0].first_solution_s);
    const std::string tail = summaryTable(t);
    EXPECT_NE(tail.find("first path of rrtstar analytic: p50 0.300 s, p99 inf, max inf"), std::string::npos) << tail;
    EXPECT_NE(tail.find("N = 4, scenario 1 (seed 1), rrtstar analytic: no path"), std::string::npos) << tail;
  }
  const std::string table = summaryTable(s);
  EXPECT_NE(table.find("first path of rrtstar analytic: p50 0.200 s, p99 0.600 s, max 0.600 s"), std::string::npos) << table;
  EXPECT_NE(table.find("N = 4, scenario 3 (seed 1), rrtstar analytic: 0.600 s"), std::string::npos) << table;
  EXPECT_NE(table.find("+4.31%"), std::string::npos) << table;
  EXPECT_NE(table.find("75.0% (3/4)"), std::string::npos) << table;
  EXPECT_NE(table.find("1.6000 +- 0.2484"), std::string::npos) << table;
  EXPECT_NE(table.find("85.4-99.0"), std::string::npos);
  EXPECT_NE(table.find("3.0k"), std::string::npos) << table;
  const std::string csv = summaryCsv(s);
  EXPECT_NE(csv.find("4,rrtstar,analytic,0.5,s,4,3,0,0.75,1.6,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",first_solution_p50_s,first_solution_p99_s,first_solution_max_s,mean_excess_over_best\n"),
            std::string::npos) << csv;
  EXPECT_NE(csv.find(",0.2,0.6,0.6,0.04305555556\n"), std::string::npos) << csv;
  const auto logs = omplBenchmarkLogs(s, trials, "host");
  ASSERT_EQ(logs.size(), 2u);
  EXPECT_EQ(logs[0].first, "N4_budget0.5.log");
  EXPECT_NE(logs[0].second.find("4 runs\n"), std::string::npos);
  EXPECT_NE(logs[0].second.find("0.5; 0; nan; 0.6; 3; 6000; \n"), std::string::npos) << logs[0].second;
}
