// Path files (planner/path_io.h): a planned path's record round-trips; bad files are refused.
// Part of the test_plan program (tests/CMakeLists.txt).
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/io/input_error.h"
#include "ezlift/planner/path_io.h"
#include "ezlift/planner/plan.h"
#include "planner/plan_test_support.h"

using namespace ezlift;
using namespace ezlift::geometry;
using namespace ezlift::planner;
using namespace ezlift::plan_test;

TEST(PathIo, RoundTripAndStrictness) {
  const Scenario s = smallScenario();
  const AnalyticChecker checker(s.zones, s.domain);
  PlanOptions opt;
  opt.time_budget_s = 0.2 * kBudgetScale;
  opt.threads = 1;  // one search: the record then has no "threads"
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
