// Monte Carlo study library: protocol, seeds and shards, reading budgets off one anytime run,
// records, the crash-safe trials file, the summary statistics (recomputed by hand), merging.
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/dubins.h"
#include "ezlift/io/input_error.h"
#include "ezlift/study/monte_carlo_study.h"
#include "ezlift/study/monte_carlo_summary.h"
#include "ezlift/study/trials_file.h"
#include "study/study_records.h"

using namespace ezlift;
using namespace ezlift::planner;
using namespace ezlift::study;
using ezlift::study_test::filterRecord;

namespace {

MonteCarloProtocol smallProtocol() {
  MonteCarloProtocol p;
  p.zones = {4, 8};
  p.scenarios = 3;
  p.unit = BudgetUnit::kIterations;
  p.budgets = parseBudgets("100,300", p.unit);
  p.planners = {"rrtstar", "rrtstar+discrete"};
  p.checkers = {"analytic"};
  p.filter_budget = {"1000", 1000};
  p.filter_planner = "rrtstar";
  p.feasibility = Feasibility::kReference;  // the paper's protocol; AnySolved... tests the other
  return p;
}

std::string tempDir(const std::string& name) {
  std::string d = std::string(::testing::TempDir()) + "/ezlift_mc_" + name + "_" + std::to_string(::getpid());
  std::system(("rm -rf '" + d + "'").c_str());
  return d;
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

geometry::ControlPath pathThrough(const std::vector<geometry::LiftedState>& states, double radius = 0.1) {
  geometry::ControlPath p;
  p.start = states.front();
  p.turn_radius = radius;
  for (std::size_t i = 1; i < states.size(); ++i) p.append(geometry::shortestDubinsPath(states[i - 1], states[i], radius).pieces());
  return p;
}

}  // namespace

TEST(MonteCarloProtocol, BudgetsKeepTheirTextAndRejectBadValues) {
  const auto b = parseBudgets("0.1,0.25,1,5", BudgetUnit::kSeconds);
  ASSERT_EQ(b.size(), 4u);
  EXPECT_EQ(b[1].key, "0.25");
  EXPECT_DOUBLE_EQ(b[1].value, 0.25);
  EXPECT_THROW(parseBudgets("", BudgetUnit::kSeconds), InputError);
  EXPECT_THROW(parseBudgets("0.1,,1", BudgetUnit::kSeconds), InputError);
  EXPECT_THROW(parseBudgets("0.1,-1", BudgetUnit::kSeconds), InputError);
  EXPECT_THROW(parseBudgets("1,1.0", BudgetUnit::kSeconds), InputError);   // same value twice
  EXPECT_THROW(parseBudgets("nan", BudgetUnit::kSeconds), InputError);
  EXPECT_THROW(parseBudgets("1s", BudgetUnit::kSeconds), InputError);
  EXPECT_THROW(parseBudgets("10.5", BudgetUnit::kIterations), InputError);  // iterations are whole
  EXPECT_NO_THROW(parseBudgets("100,200", BudgetUnit::kIterations));
}

TEST(MonteCarloProtocol, ValidationNamesTheField) {
  MonteCarloProtocol p = smallProtocol();
  EXPECT_NO_THROW(validateProtocol(p));
  p.planners = {"rrtstar", "warp-drive"};
  try {
    validateProtocol(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--planners");
  }
  p = smallProtocol();
  p.planners = {"rrtstar+fast"};
  EXPECT_THROW(validateProtocol(p), InputError);
  p = smallProtocol();
  p.checkers = {"mesh", "mesh"};
  EXPECT_THROW(validateProtocol(p), InputError);
  p = smallProtocol();
  p.zones = {4, 4};
  EXPECT_THROW(validateProtocol(p), InputError);
  // The mesh checker's largest world must be meshable (meshes::kMaxZoneMeshTriangles), refused
  // up front instead of failing in every mesh trial.
  p = smallProtocol();
  p.checkers = {"analytic", "mesh"};
  p.zones = {4, 10000};
  try {
    validateProtocol(p);
    FAIL() << "10^4 meshed zones accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--zones");
  }
  p.checkers = {"analytic"};
  EXPECT_NO_THROW(validateProtocol(p));
  EXPECT_EQ(parsePlannerVariant("rrtstar+discrete").validation, MotionValidation::kDiscrete);
  EXPECT_EQ(parsePlannerVariant("rrtstar+discrete").name, "rrtstar");
  EXPECT_FALSE(budgetsFromOneRun("prmstar"));
  EXPECT_TRUE(budgetsFromOneRun("rrtstar"));
}

TEST(MonteCarloProtocol, JsonRoundTripAndDifference) {
  const MonteCarloProtocol p = smallProtocol();
  const MonteCarloProtocol q = protocolFromJson(protocolToJson(p), "x.json");
  EXPECT_EQ(protocolDifference(p, q), "");
  MonteCarloProtocol r = p;
  r.scenarios = 4;
  EXPECT_EQ(protocolDifference(p, r), "scenarios");
  EXPECT_THROW(protocolFromJson("{\"zones\": [4]}", "x.json"), InputError);
  EXPECT_THROW(protocolFromJson("not json", "x.json"), InputError);
  std::string bad = protocolToJson(p);
  bad.replace(bad.find("\"rrtstar\""), 9, "\"bogus\"");
  EXPECT_THROW(protocolFromJson(bad, "x.json"), InputError);
  // A cardioid protocol writes no model keys (older studies' files unchanged); a BEZ one does,
  // reads back equal, and differs from the cardioid one.
  EXPECT_EQ(protocolToJson(p).find("zone_model"), std::string::npos);
  MonteCarloProtocol b = p;
  b.zone_model = "bez";
  b.capture_radius = 0.02;
  const std::string bj = protocolToJson(b);
  EXPECT_NE(bj.find("\"zone_model\":\"bez\""), std::string::npos) << bj;
  const MonteCarloProtocol bq = protocolFromJson(bj, "x.json");
  EXPECT_EQ(bq.zone_model, "bez");
  EXPECT_EQ(bq.capture_radius, 0.02);
  EXPECT_EQ(bq.speed_ratio, 0.5);
  EXPECT_EQ(protocolDifference(p, b), "capture_radius");  // either way round: a study cannot mix models
  EXPECT_EQ(protocolDifference(b, p), "capture_radius");
  const geometry::Scenario sc = makeScenario(bq, scenarioRef(bq, 4, 0));
  ASSERT_EQ(sc.zones.size(), 4u);
  EXPECT_EQ(sc.zones[0].range().name(), "bez");
  std::string badb = bj;
  badb.replace(badb.find("0.5"), 3, "1.5");  // speed_ratio outside (0, 1)
  EXPECT_THROW(protocolFromJson(badb, "x.json"), InputError);
  std::string nomodel = bj;
  nomodel.replace(nomodel.find("\"zone_model\":\"bez\""), 18, "\"zone_modex\":\"bez\"");
  EXPECT_THROW(protocolFromJson(nomodel, "x.json"), InputError);
}

TEST(MonteCarloProtocol, ShardsPartitionTheScenariosDeterministically) {
  const MonteCarloProtocol p = smallProtocol();
  const auto all = studyScenarios(p);
  ASSERT_EQ(all.size(), 6u);
  std::set<std::string> seen;
  for (int i = 0; i < 4; ++i) {
    for (const auto& s : studyScenarios(p, {i, 4})) EXPECT_TRUE(seen.insert(filterKeyString(s.zones, s.index)).second);
  }
  EXPECT_EQ(seen.size(), all.size());
  EXPECT_EQ(parseShard("2/5").index, 2);
  EXPECT_EQ(parseShard("2/5").count, 5);
  for (const char* bad : {"5/5", "-1/3", "1/0", "1", "a/b", "1/2/3", "/2", "1/"}) EXPECT_THROW(parseShard(bad), InputError) << bad;
  // Seeds are pinned: scenario k of size N is the same on every machine.
  EXPECT_EQ(scenarioSeed(1, 4, 0), scenarioSeed(1, 4, 0));
  EXPECT_NE(scenarioSeed(1, 4, 0), scenarioSeed(1, 4, 1));
  EXPECT_NE(scenarioSeed(1, 4, 0), scenarioSeed(2, 4, 0));
  EXPECT_EQ(scenarioSeed(1, 4, 0), 6777408662354021374ull);
  EXPECT_GE(plannerSeed(0), 1u);
  const geometry::Scenario a = makeScenario(all[3]), b = makeScenario(scenarioRef(p, all[3].zones, all[3].index));
  ASSERT_EQ(a.zones.size(), 8u);
  for (std::size_t i = 0; i < a.zones.size(); ++i) EXPECT_EQ(a.zones[i].center(), b.zones[i].center());
  // Trials: scenario by scenario, then planner, then checker.
  const auto trials = studyTrials(p, all);
  ASSERT_EQ(trials.size(), 12u);
  EXPECT_EQ(trialKeyString(trials[1]), "4/0/rrtstar+discrete/analytic");
}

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

TEST(TrialsFile, PartialLastLineIsDroppedAndCutOff) {
  const std::string dir = tempDir("file");
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  const std::string path = dir + "/t.jsonl";
  {
    TrialsFileAppender f(path);
    EXPECT_TRUE(f.existing().lines.empty());
    f.append("{\"a\":1}");
    f.append("{\"a\":2}");
  }
  // A run killed in the middle of a write leaves a partial line.
  std::ofstream(path, std::ios::app) << "{\"a\":3, \"b\": [1, 2";
  {
    const TrialsFileContents c = readTrialsFile(path);
    EXPECT_EQ(c.lines.size(), 2u);
    EXPECT_TRUE(c.dropped_partial_last_line);
    TrialsFileAppender f(path);
    EXPECT_EQ(f.existing().lines.size(), 2u);
    f.append("{\"a\":3}");
  }
  EXPECT_EQ(readFile(path), "{\"a\":1}\n{\"a\":2}\n{\"a\":3}\n");
  // A complete but corrupt last line (e.g. garbage after a crash of the file system) is redone too.
  std::ofstream(path, std::ios::app) << "{\"a\":4}}\n";
  EXPECT_EQ(readTrialsFile(path).lines.size(), 3u);
  EXPECT_TRUE(readTrialsFile(path).dropped_partial_last_line);
  // Damage elsewhere is an error, not silently skipped.
  writeFile(path, "{\"a\":1}\ngarbage\n{\"a\":3}\n");
  EXPECT_THROW(readTrialsFile(path), InputError);
  EXPECT_THROW(TrialsFileAppender{path}, InputError);
  // A second process cannot hold the directory lock (flock locks per open file).
  {
    DirectoryLock lock(dir);
    EXPECT_THROW(DirectoryLock{dir}, InputError);
  }
  EXPECT_NO_THROW(DirectoryLock{dir});
  std::system(("rm -rf '" + dir + "'").c_str());
}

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

TEST(MonteCarloStudy, MergeRefusesMixedProtocolsAndDuplicateShards) {
  const std::string base = tempDir("merge");
  ASSERT_EQ(::mkdir(base.c_str(), 0755), 0);
  const MonteCarloProtocol p = smallProtocol();
  MonteCarloProtocol q = p;
  q.seed = 7;
  prepareStudyDirectory(base + "/a", p, {0, 2});
  prepareStudyDirectory(base + "/b", p, {1, 2});
  prepareStudyDirectory(base + "/c", q, {1, 2});
  prepareStudyDirectory(base + "/d", p, {0, 2});
  EXPECT_THROW(mergeStudies(base + "/m1", {base + "/a", base + "/c"}), InputError);
  EXPECT_THROW(mergeStudies(base + "/m2", {base + "/a", base + "/d"}), InputError);
  EXPECT_THROW(prepareStudyDirectory(base + "/a", q, {0, 2}), InputError);  // resume with another protocol
  EXPECT_THROW(prepareStudyDirectory(base + "/a", p, {1, 2}), InputError);  // or another shard
  const MergeReport r = mergeStudies(base + "/m3", {base + "/a", base + "/b"});
  EXPECT_EQ(r.trials, 0u);
  EXPECT_EQ(r.expected_trials, 12u);
  EXPECT_TRUE(r.missing_shards.empty());
  EXPECT_THROW(mergeStudies(base + "/m3", {base + "/a", base + "/b"}), InputError);  // output not empty
  writeFile(base + "/a/protocol.json", "{\"format\": \"ezlift-montecarlo/1\", \"protocol\": {\"zones\": [4]}, \"shard\": \"0/2\"}");
  EXPECT_THROW(readStudyDirectory(base + "/a"), InputError);
  std::system(("rm -rf '" + base + "'").c_str());
}

TEST(MonteCarloStudy, FailedUnitsAreRecordedOrRetriedNeverGuessed) {
  const std::string dir = tempDir("failures");
  MonteCarloProtocol p = smallProtocol();
  p.zones = {4};
  p.scenarios = 2;
  p.planners = {"rrtstar"};
  const WorkExecutor real = inProcessExecutor(p);
  StudyOptions o;
  o.dir = dir;
  o.jobs = 2;
  // Scenario 0's reference run crashes; scenario 1's trial prints garbage.
  o.executor = [&](const WorkUnit& u) -> std::string {
    if (u.kind == WorkUnit::Kind::kFilter && u.scenario == 0) throw std::runtime_error("killed by signal 6");
    if (u.kind == WorkUnit::Kind::kFilter) {  // a valid verdict (checked against the protocol)
      return filterToJsonLine(filterRecord(p, u.zones, u.scenario, true, 1.5));
    }
    return "not json";
  };
  StudyReport r = runStudy(p, o);
  EXPECT_EQ(r.trials_total, 2u);
  EXPECT_EQ(r.trials_left, 1u);   // scenario 0: feasibility unknown, its trial not run
  EXPECT_EQ(r.trials_run, 1u);    // scenario 1: the failed trial is recorded
  EXPECT_EQ(r.failed_units, 2u);
  auto trials = readTrialRecords(dir);
  ASSERT_EQ(trials.size(), 1u);
  EXPECT_EQ(trials[0].key.scenario, 1);
  EXPECT_FALSE(trials[0].error.empty());
  EXPECT_FALSE(trials[0].budgets[0].second.solved);
  EXPECT_EQ(readFilterRecords(dir).size(), 1u);
  // A resume with a working executor retries the reference run and runs the missing trial only.
  o.executor = real;
  r = runStudy(p, o);
  EXPECT_EQ(r.trials_already_done, 1u);
  EXPECT_EQ(r.trials_run, 1u);
  EXPECT_EQ(r.trials_left, 0u);
  trials = readTrialRecords(dir);
  ASSERT_EQ(trials.size(), 2u);
  EXPECT_EQ(trials[1].key.scenario, 0);
  EXPECT_EQ(readFilterRecords(dir).size(), 2u);
  std::system(("rm -rf '" + dir + "'").c_str());
}

namespace {

FilterRecord validFilter(const MonteCarloProtocol& p, int zones, int k, bool feasible) {
  return filterRecord(p, zones, k, feasible, feasible ? std::optional<double>(1.48) : std::nullopt, 0.01);
}

TrialRecord validTrial(const MonteCarloProtocol& p, int zones, int k, const std::string& planner, bool feasible) {
  TrialRecord t = infeasibleTrial(p, {zones, k, planner, "analytic"});
  if (feasible) {
    t.feasible = t.planned = true;
    t.budgets = {{"100", {true, 1.52}}, {"300", {true, 1.49}}};
    t.first_solution_s = 0.001;
    t.verified = true;
    t.runs = 1;
    t.planning_s = 0.02;
    t.message.clear();
  }
  return t;
}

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

// Issue 21 (11): `montecarlo summary` (readStudyRecords) and a resume refuse such a directory the
// same way; a torn last line from a killed run stays tolerated.
TEST(MonteCarloStudy, SummaryAndResumeRefuseInvalidRecords) {
  const std::string dir = tempDir("invalid");
  MonteCarloProtocol p = smallProtocol();
  p.zones = {4};
  p.scenarios = 2;
  p.planners = {"rrtstar"};
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  prepareStudyDirectory(dir, p, {});
  const std::string filters = filterToJsonLine(validFilter(p, 4, 0, true)) + "\n" + filterToJsonLine(validFilter(p, 4, 1, true)) + "\n";
  const std::string trial = trialToJsonLine(validTrial(p, 4, 0, "rrtstar", true));
  writeFile(dir + "/filter.jsonl", filters);
  writeFile(dir + "/trials.jsonl", trial + "\n" + trial.substr(0, 40));  // torn last line: fine
  EXPECT_EQ(readStudyRecords(dir).trials.size(), 1u);
  writeFile(dir + "/trials.jsonl", trial + "\n" + trial + "\n");
  StudyOptions o;
  o.dir = dir;
  o.executor = [](const WorkUnit&) -> std::string {
    ADD_FAILURE() << "a refused directory ran a unit";
    return "";
  };
  for (int attempt = 0; attempt < 2; ++attempt) {
    try {
      if (attempt == 0) {
        readStudyRecords(dir);
      } else {
        runStudy(p, o);
      }
      ADD_FAILURE() << "duplicate trial accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), dir + "/trials.jsonl: line 2") << e.what();
      EXPECT_EQ(e.field(), "(record)") << e.what();
    }
  }
  EXPECT_EQ(readFile(dir + "/trials.jsonl"), trial + "\n" + trial + "\n");  // left as it was
  std::system(("rm -rf '" + dir + "'").c_str());
}

// Issue 21 (4): the protocol was written before the lock was taken, so a second run of another
// protocol overwrote protocol.json under the first one's workers. Now a run that cannot take the
// lock writes nothing, whatever its protocol; the directory stays the holder's.
TEST(MonteCarloStudy, TheLockIsTakenBeforeAnythingIsWritten) {
  const std::string dir = tempDir("lock");
  const MonteCarloProtocol p = smallProtocol();
  MonteCarloProtocol q = p;
  q.zones = {8};
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  StudyOptions o;
  o.dir = dir;
  o.executor = [](const WorkUnit&) -> std::string {
    ADD_FAILURE() << "a refused run ran a unit";
    return "";
  };
  const auto expectLockRefused = [&](const MonteCarloProtocol& protocol) {
    try {
      runStudy(protocol, o);
      ADD_FAILURE() << "a second run was let in";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "(lock)") << e.what();
      EXPECT_NE(e.reason().find("pid " + std::to_string(::getpid())), std::string::npos) << e.what();
    }
  };
  {
    const DirectoryLock holder(dir);  // the first run
    expectLockRefused(q);
    struct stat st {};
    EXPECT_NE(::stat((dir + "/protocol.json").c_str(), &st), 0) << "the refused run wrote protocol.json";
    prepareStudyDirectory(dir, p, {});  // the holder's protocol
    const std::string before = readFile(dir + "/protocol.json");
    expectLockRefused(q);
    expectLockRefused(p);  // the same protocol at the same time: refused too (no waiting)
    EXPECT_EQ(readFile(dir + "/protocol.json"), before);
    EXPECT_NE(::stat((dir + "/trials.jsonl").c_str(), &st), 0);
    // A merge into a directory another process is using is refused as well.
    const std::string out = dir + "/merged";
    ASSERT_EQ(::mkdir(out.c_str(), 0755), 0);
    const DirectoryLock merging(out);
    try {
      mergeStudies(out, {dir});
      ADD_FAILURE() << "merge into a locked directory";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "(lock)") << e.what();
    }
  }
  // Afterwards the other protocol is refused by the stored one, never mixed in.
  try {
    runStudy(q, o);
    ADD_FAILURE() << "mixed protocols";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "protocol.zones") << e.what();
  }
  std::system(("rm -rf '" + dir + "'").c_str());
}

// Issue 21 (12): a failing mkdir reported the errno of a later stat ("No such file or
// directory" for a read-only parent). Every failing call reports its own errno.
TEST(MonteCarloStudy, ErrorsReportTheFailingCallsOwnErrno) {
  const std::string base = tempDir("errno");
  ASSERT_EQ(::mkdir(base.c_str(), 0755), 0);
  StudyOptions o;
  o.executor = [](const WorkUnit&) -> std::string { return ""; };
  const auto expectError = [&](const std::string& dir, const std::string& reason) {
    o.dir = dir;
    try {
      runStudy(smallProtocol(), o);
      ADD_FAILURE() << dir << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
    }
  };
  writeFile(base + "/file", "x");
  expectError(base + "/file", "exists and is not a directory");
  expectError(base + "/file/sub", "Not a directory");
  if (::geteuid() != 0) {  // root passes permission bits (the CLI test drops to nobody for this)
    ASSERT_EQ(::mkdir((base + "/ro").c_str(), 0555), 0);
    expectError(base + "/ro/study", "cannot create: Permission denied");
    ASSERT_EQ(::mkdir((base + "/ro2").c_str(), 0755), 0);
    writeFile(base + "/ro2/trials.jsonl", "");
    ASSERT_EQ(::chmod((base + "/ro2/trials.jsonl").c_str(), 0), 0);
    EXPECT_THROW(readTrialsFile(base + "/ro2/trials.jsonl"), InputError);  // was: silently no records
  }
  // Not a regular file: an error, not an empty study.
  ASSERT_EQ(::mkdir((base + "/d.jsonl").c_str(), 0755), 0);
  EXPECT_THROW(readTrialsFile(base + "/d.jsonl"), InputError);
  std::system(("chmod -R u+rwx '" + base + "'; rm -rf '" + base + "'").c_str());
}

// A write that fails half-way (a full disk; here the file size limit) must not leave a torn line
// that later appends would bury in the middle of the file (which no resume could get past).
TEST(TrialsFile, AFailedAppendLeavesNoTornLineBehind) {
  const std::string dir = tempDir("full");
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  const std::string path = dir + "/t.jsonl";
  const std::string record = "{\"a\":\"" + std::string(50, 'x') + "\"}";  // 58 bytes + newline
  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto previous = std::signal(SIGXFSZ, SIG_IGN);  // EFBIG instead of the signal
  {
    TrialsFileAppender f(path);
    struct rlimit small = old;
    small.rlim_cur = 100;  // room for one record and part of a second
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    f.append(record);
    EXPECT_THROW(f.append(record), InputError);
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &old), 0);
    EXPECT_THROW(f.append(record), InputError);  // refused after a failure
  }
  std::signal(SIGXFSZ, previous);
  EXPECT_EQ(readFile(path), record + "\n");
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(MonteCarloStudy, AnySolvedFeasibilityKeepsScenariosTheReferenceRunMissed) {
  for (const Feasibility mode : {Feasibility::kAnySolved, Feasibility::kReference}) {
    const bool any = mode == Feasibility::kAnySolved;
    const std::string dir = tempDir(any ? "any_solved" : "reference");
    MonteCarloProtocol p = smallProtocol();
    p.zones = {4};
    p.scenarios = 1;
    p.budgets = parseBudgets("2000", p.unit);
    p.planners = {"connect-rrtstar"};
    p.feasibility = mode;
    const WorkExecutor real = inProcessExecutor(p);
    StudyOptions o;
    o.dir = dir;
    o.executor = [&](const WorkUnit& u) -> std::string {
      if (u.kind != WorkUnit::Kind::kFilter) return real(u);
      return filterToJsonLine(filterRecord(p, u.zones, u.scenario, false));  // the reference run "misses" it
    };
    runStudy(p, o);
    const StudyRecords records = readStudyRecords(dir);  // every record re-checked on reading
    ASSERT_EQ(records.trials.size(), 1u);
    const TrialRecord& t = records.trials.front();
    EXPECT_FALSE(t.feasible);  // the reference run's verdict, whatever the mode
    EXPECT_EQ(t.planned, any);
    ASSERT_EQ(t.budgets.size(), 1u);
    EXPECT_EQ(t.budgets.front().second.solved, any) << t.message;
    const StudySummary s = summarizeStudy(p, records.trials, records.filters, Shard{});
    EXPECT_EQ(s.per_zone_count.front().infeasible, any ? 0u : 1u);
    ASSERT_EQ(s.rows.size(), 1u);
    EXPECT_EQ(s.rows.front().feasible, any ? 1u : 0u);
    EXPECT_EQ(s.rows.front().solved, any ? 1u : 0u);
    EXPECT_EQ(protocolFromJson(protocolToJson(p), "protocol").feasibility, mode);
    // The records' rules follow the mode: under any_solved every trial is planned.
    TrialRecord unplanned = t;
    unplanned.planned = false;
    unplanned.budgets.front().second = BudgetOutcome{};
    if (any) {
      EXPECT_THROW(checkTrialRecord(p, Shard{}, unplanned, "t"), InputError);
    } else {
      EXPECT_NO_THROW(checkTrialRecord(p, Shard{}, unplanned, "t"));
    }
    std::system(("rm -rf '" + dir + "'").c_str());
  }
  // A protocol.json written before the key existed is read as the paper's protocol.
  MonteCarloProtocol p = smallProtocol();
  std::string text = protocolToJson(p);
  EXPECT_EQ(text.find("feasibility"), std::string::npos);
  EXPECT_EQ(protocolFromJson(text, "protocol").feasibility, Feasibility::kReference);
  text.insert(text.size() - 1, ",\"feasibility\":\"sometimes\"");
  EXPECT_THROW(protocolFromJson(text, "protocol"), InputError);
}
