// The Monte Carlo protocol (study/monte_carlo_protocol.h): budgets, validation, JSON, shards.
// Part of the test_monte_carlo program (tests/CMakeLists.txt).
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ezlift/io/input_error.h"
#include "ezlift/study/monte_carlo_protocol.h"
#include "ezlift/study/monte_carlo_trial.h"
#include "study/monte_carlo_test_support.h"

using namespace ezlift;
using namespace ezlift::planner;
using namespace ezlift::study;
using namespace ezlift::study_test;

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

TEST(MonteCarloProtocol, PlannerConfigurationsCarryCheckedParameters) {
  const PlannerVariant v = parsePlannerVariant("connect-rrtstar:coarse_astar=0:astar.weight=2");
  EXPECT_EQ(v.name, "connect-rrtstar");
  EXPECT_EQ(v.validation, MotionValidation::kPieces);
  const std::vector<ezlift::planner::PlannerParam> want = {{"coarse_astar", "0"}, {"astar.weight", "2"}};
  EXPECT_EQ(v.params, want);
  const PlannerVariant d = parsePlannerVariant("rrtstar+discrete:range=0.2");
  EXPECT_EQ(d.name, "rrtstar");
  EXPECT_EQ(d.validation, MotionValidation::kDiscrete);
  EXPECT_EQ(d.params, (std::vector<ezlift::planner::PlannerParam>{{"range", "0.2"}}));
  EXPECT_TRUE(parsePlannerVariant("rrtstar").params.empty());
  // Refused up front, naming the field: the form, the planner's own keys and ranges.
  for (const char* bad : {"rrtstar:", "rrtstar:range", "rrtstar:=1", "rrtstar:range=", "rrtstar:range=0.2:", "rrtstar:bogus=1",
                          "rrtstar:range=-1", "rrtstar:range=0.2:range=0.3", "rrtstar: range=1", "rrtstar:range=1/2",
                          "connect-rrtstar:coarse_astar=maybe", "rrtstar:range=0.2+discrete", "warp:range=1"}) {
    try {
      parsePlannerVariant(bad, "planners");
      FAIL() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "planners") << bad;
    }
  }
  // A study of two configurations of one planner; its protocol.json keeps them as written.
  MonteCarloProtocol p = smallProtocol();
  p.planners = {"connect-rrtstar", "connect-rrtstar:coarse_astar=0"};
  EXPECT_NO_THROW(validateProtocol(p));
  EXPECT_EQ(protocolFromJson(protocolToJson(p), "x.json").planners, p.planners);
  p.filter_planner = "connect-rrtstar:coarse_astar=0";
  EXPECT_NO_THROW(validateProtocol(p));
  EXPECT_EQ(studyPlanOptions(p, parsePlannerVariant(p.planners[1]), 1.0, 7).params,
            (std::vector<ezlift::planner::PlannerParam>{{"coarse_astar", "0"}}));
  p.planners = {"connect-rrtstar:restarts=99"};
  EXPECT_THROW(validateProtocol(p), InputError);
  // One configuration written two ways is refused: parameter order, number spelling, booleans.
  for (const auto& twice : std::vector<std::vector<std::string>>{
           {"rrtconnect:range=0.05:restart_after=0", "rrtconnect:restart_after=0:range=0.05"},
           {"rrtconnect:range=0.05", "rrtconnect:range=5e-2"},
           {"connect-rrtstar:coarse_astar=0", "connect-rrtstar:coarse_astar=false"},
           {"rrtstar", "rrtstar"}}) {
    p.planners = twice;
    try {
      validateProtocol(p);
      FAIL() << twice[0] << " and " << twice[1] << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "--planners");
    }
  }
  p.planners = {"rrtconnect:range=0.05", "rrtconnect:range=0.06", "rrtconnect+discrete:range=0.05"};
  EXPECT_NO_THROW(validateProtocol(p));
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

TEST(MonteCarloProtocol, ThreadCountsAreAStudyDimension) {
  EXPECT_EQ(parseThreadCounts("1,2"), (std::vector<unsigned int>{1, 2}));
  EXPECT_EQ(parseThreadCounts("256"), (std::vector<unsigned int>{256}));
  const std::vector<unsigned int> all = parseThreadCounts("0");  // resolved here, stored resolved
  ASSERT_EQ(all.size(), 1u);
  EXPECT_GE(all.front(), 1u);
  EXPECT_LE(all.front(), kMaxPlanThreads);
  for (const char* bad : {"", "-1", "257", "x", "1,1", "1,", "2.5", " 2", "99999"}) {
    try {
      parseThreadCounts(bad);
      FAIL() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "--threads") << bad;
    }
  }
  // A repeated count names the resolution of 0 only when a 0 was given.
  const auto reason = [](const std::string& text) {
    try {
      parseThreadCounts(text);
    } catch (const InputError& e) {
      return e.reason();
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(reason("1,1"), "thread count 1 is listed twice");
  const std::string here = std::to_string(all.front());
  EXPECT_EQ(reason("0," + here), "thread count " + here + " is listed twice (0 resolves to " + here + " here)");
  // K > 1 only with the portfolio planners; refused up front naming both flags.
  MonteCarloProtocol p = smallProtocol();  // rrtstar, rrtstar+discrete
  p.threads = {1, 2};
  try {
    validateProtocol(p);
    FAIL() << "threads 2 accepted with rrtstar";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--threads");
    EXPECT_NE(e.reason().find("--planners has 'rrtstar'"), std::string::npos) << e.reason();
  }
  p.planners = {"rrtconnect", "connect-rrtstar+discrete"};
  EXPECT_NO_THROW(validateProtocol(p));
  p.threads = {2, 2};
  EXPECT_THROW(validateProtocol(p), InputError);
  p.threads = {};
  EXPECT_THROW(validateProtocol(p), InputError);
  p.threads = {0};
  EXPECT_THROW(validateProtocol(p), InputError);
  p.threads = {1, 2};
  // protocol.json: "threads" only when not [1]; round trip; a different list differs in "threads".
  MonteCarloProtocol one = p;
  one.threads = {1};
  EXPECT_EQ(protocolToJson(one).find("threads"), std::string::npos);
  EXPECT_EQ(protocolToJson(smallProtocol()).find("threads"), std::string::npos);  // older studies' files unchanged
  EXPECT_EQ(protocolFromJson(protocolToJson(one), "x.json").threads, (std::vector<unsigned int>{1}));
  const std::string j = protocolToJson(p);
  EXPECT_NE(j.find("\"threads\":[1,2]"), std::string::npos) << j;
  EXPECT_EQ(protocolFromJson(j, "x.json").threads, p.threads);
  EXPECT_EQ(protocolDifference(p, one), "threads");
  EXPECT_EQ(protocolDifference(one, p), "threads");
  for (const char* bad : {"[1]", "[0,2]", "[2,2]", "[]", "\"2\"", "[300]", "[2.5]"}) {
    std::string b = j;
    b.replace(b.find("[1,2]"), 5, bad);
    EXPECT_THROW(protocolFromJson(b, "x.json"), InputError) << bad;
  }
  std::string rrt = j;
  rrt.replace(rrt.find("\"rrtconnect\""), 12, "\"rrtstar\"");
  EXPECT_THROW(protocolFromJson(rrt, "x.json"), InputError);
  // Trials: scenario, planner, checker, threads; keys of threads 1 as before.
  p.zones = {4};
  p.scenarios = 2;
  const std::vector<TrialKey> t = studyTrials(p, studyScenarios(p));
  ASSERT_EQ(t.size(), 8u);
  EXPECT_EQ(trialKeyString(t[0]), "4/0/rrtconnect/analytic");
  EXPECT_EQ(trialKeyString(t[1]), "4/0/rrtconnect/analytic/t2");
  EXPECT_EQ(t[1].threads, 2u);
  EXPECT_FALSE(t[0] == t[1]);
}
