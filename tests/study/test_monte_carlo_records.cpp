// The checks of a study's records against its protocol (study/monte_carlo_records.h). Part of
// the test_monte_carlo program (tests/CMakeLists.txt).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ezlift/io/input_error.h"
#include "ezlift/study/monte_carlo_records.h"
#include "ezlift/study/monte_carlo_summary.h"
#include "ezlift/study/monte_carlo_trial.h"
#include "study/monte_carlo_test_support.h"

using namespace ezlift;
using namespace ezlift::planner;
using namespace ezlift::study;
using namespace ezlift::study_test;

namespace {

// Expects parseStudyRecords to refuse with InputError(source, field, ...).
void expectRefused(const MonteCarloProtocol& p, const Shard& shard, const std::vector<std::string>& filters,
                   const std::vector<std::string>& trials, const std::string& source, const std::string& field,
                   const std::string& reason_part = "") {
  try {
    parseStudyRecords(p, shard, filters, "filter.jsonl", trials, "trials.jsonl");
    ADD_FAILURE() << "accepted; expected " << source << ": " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), source) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.reason().find(reason_part), std::string::npos) << e.what();
  }
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from << " not in " << s;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

}  // namespace

// Issue 21 (11): duplicated lines, scenarios outside the protocol, negative lengths and records
// of other protocols were counted by the summary and resumed from; each is refused, naming the
// file, the line and the field.
TEST(MonteCarloRecords, EveryRecordIsCheckedAgainstTheProtocol) {
  const MonteCarloProtocol p = smallProtocol();
  const std::vector<std::string> filters = {filterToJsonLine(validFilter(p, 4, 0, true)),
                                            filterToJsonLine(validFilter(p, 4, 1, false))};
  const std::string feasible = trialToJsonLine(validTrial(p, 4, 0, "rrtstar", true));
  const std::string infeasible = trialToJsonLine(validTrial(p, 4, 1, "rrtstar", false));
  const std::vector<std::string> trials = {feasible, infeasible};
  const StudyRecords ok = parseStudyRecords(p, {}, filters, "filter.jsonl", trials, "trials.jsonl");
  ASSERT_EQ(ok.filters.size(), 2u);
  ASSERT_EQ(ok.trials.size(), 2u);
  EXPECT_EQ(summarizeStudy(p, ok.trials, ok.filters).trials_present, 2u);

  const auto withTrial = [&](const std::string& line) { return std::vector<std::string>{feasible, infeasible, line}; };
  // A duplicated line ("42 of 40 trials present").
  expectRefused(p, {}, filters, withTrial(feasible), "trials.jsonl: line 3", "(record)", "also on line 1");
  // A scenario outside the protocol, a zone count outside it (also one that would wrap to 4).
  TrialRecord t = validTrial(p, 4, 0, "rrtstar", true);
  t.key.scenario = 77;
  expectRefused(p, {}, filters, withTrial(trialToJsonLine(t)), "trials.jsonl: line 3", "scenario", "outside");
  t = validTrial(p, 4, 0, "rrtstar", true);
  t.key.zones = 12;
  expectRefused(p, {}, filters, withTrial(trialToJsonLine(t)), "trials.jsonl: line 3", "zones");
  expectRefused(p, {}, filters, withTrial(replaced(feasible, "\"zones\":4", "\"zones\":4294967300")), "trials.jsonl: line 3",
                "zones", "out of range");
  // A negative length, a budget of another protocol, a missing budget.
  expectRefused(p, {}, filters, {replaced(feasible, "1.52", "-5"), infeasible}, "trials.jsonl: line 1", "budgets.100.length");
  expectRefused(p, {}, filters, {replaced(feasible, "\"100\":", "\"100.0\":"), infeasible}, "trials.jsonl: line 1",
                "budgets.100.0", "not a budget");
  t = validTrial(p, 4, 0, "rrtstar", true);
  t.budgets.pop_back();
  expectRefused(p, {}, filters, {trialToJsonLine(t), infeasible}, "trials.jsonl: line 1", "budgets.300", "missing");
  // Records of another study seed (two runs mixed in one directory).
  MonteCarloProtocol other = p;
  other.seed = 2;
  t = validTrial(other, 4, 0, "rrtstar", true);
  expectRefused(p, {}, filters, {trialToJsonLine(t), infeasible}, "trials.jsonl: line 1", "scenario_seed");
  t = validTrial(p, 4, 0, "rrtstar", true);
  t.seed += 1;
  expectRefused(p, {}, filters, {trialToJsonLine(t), infeasible}, "trials.jsonl: line 1", "seed");
  // Planners and checkers of the protocol only.
  expectRefused(p, {}, filters, {replaced(feasible, "\"rrtstar\"", "\"rrtconnect\""), infeasible}, "trials.jsonl: line 1",
                "planner");
  expectRefused(p, {}, filters, {replaced(feasible, "\"analytic\"", "\"mesh\""), infeasible}, "trials.jsonl: line 1", "checker");
  // Feasibility consistent with the verdicts ("40/41 against 39 feasible").
  t = validTrial(p, 4, 1, "rrtstar+discrete", true);
  expectRefused(p, {}, filters, withTrial(trialToJsonLine(t)), "trials.jsonl: line 3", "feasible", "infeasible");
  t = validTrial(p, 8, 0, "rrtstar", true);
  expectRefused(p, {}, filters, withTrial(trialToJsonLine(t)), "trials.jsonl: line 3", "feasible", "no verdict");
  t = validTrial(p, 4, 1, "rrtstar+discrete", false);
  t.budgets[0].second = {true, 1.5};
  expectRefused(p, {}, filters, withTrial(trialToJsonLine(t)), "trials.jsonl: line 3", "budgets.100.solved");
  t = validTrial(p, 4, 0, "rrtstar+discrete", true);
  t.error = "killed by signal 6";
  expectRefused(p, {}, filters, withTrial(trialToJsonLine(t)), "trials.jsonl: line 3", "budgets.100.solved");
  t = validTrial(p, 4, 0, "rrtstar+discrete", true);
  t.planned = false;
  expectRefused(p, {}, filters, withTrial(trialToJsonLine(t)), "trials.jsonl: line 3", "planned");
  // Filter lines: once per scenario, the protocol's reference planner and budget, a length iff feasible.
  expectRefused(p, {}, {filters[0], filters[1], filters[0]}, trials, "filter.jsonl: line 3", "(record)", "also decided on line 1");
  FilterRecord f = validFilter(p, 4, 0, true);
  f.planner = "rrtconnect";
  expectRefused(p, {}, {filterToJsonLine(f), filters[1]}, trials, "filter.jsonl: line 1", "planner");
  f = validFilter(p, 4, 0, true);
  f.budget = "10";
  expectRefused(p, {}, {filterToJsonLine(f), filters[1]}, trials, "filter.jsonl: line 1", "budget");
  f = validFilter(p, 4, 0, true);
  f.length.reset();
  expectRefused(p, {}, {filterToJsonLine(f), filters[1]}, trials, "filter.jsonl: line 1", "length");
  // The directory's shard only: 4/0 is at position 0, not in shard 1/2.
  expectRefused(p, {1, 2}, filters, trials, "filter.jsonl: line 1", "scenario", "shard 1/2");
  // A seed above 2^32 - 1 is not truncated into another.
  expectRefused(p, {}, filters, {replaced(feasible, "\"seed\":", "\"seed\":4294967296"), infeasible}, "trials.jsonl: line 1", "seed");
}
