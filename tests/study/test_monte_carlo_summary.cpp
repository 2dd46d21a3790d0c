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
  const std::string table = summaryTable(s);
  EXPECT_NE(table.find("75.0% (3/4)"), std::string::npos) << table;
  EXPECT_NE(table.find("1.6000 +- 0.2484"), std::string::npos) << table;
  EXPECT_NE(table.find("85.4-99.0"), std::string::npos);
  EXPECT_NE(table.find("3.0k"), std::string::npos) << table;
  const std::string csv = summaryCsv(s);
  EXPECT_NE(csv.find("4,rrtstar,analytic,0.5,s,4,3,0,0.75,1.6,"), std::string::npos) << csv;
  const auto logs = omplBenchmarkLogs(s, trials, "host");
  ASSERT_EQ(logs.size(), 2u);
  EXPECT_EQ(logs[0].first, "N4_budget0.5.log");
  EXPECT_NE(logs[0].second.find("4 runs\n"), std::string::npos);
  EXPECT_NE(logs[0].second.find("0.5; 0; nan; 0.6; 3; 6000; \n"), std::string::npos) << logs[0].second;
}
