// Planning scales of a risk level, and the risk block of path files.
#include <cmath>
#include <limits>
#include <memory>

#include <gtest/gtest.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/normal_distribution.h"
#include "ezlift/geometry/scaled_range.h"
#include "ezlift/planner/path_io.h"
#include "ezlift/planner/plan.h"
#include "ezlift/planner/risk_level.h"

using namespace ezlift;
using namespace ezlift::planner;

namespace {
geometry::Scenario withSigmas(double sigma_even) {
  geometry::Scenario s = geometry::defaultScenario();
  for (std::size_t i = 0; i < s.zones.size(); i += 2) {
    s.zones[i] = geometry::EngagementZone(s.zones[i].center(), s.zones[i].rangePtr(), sigma_even);
  }
  return s;
}
}  // namespace

TEST(RiskLevel, PlanningScales) {
  const geometry::Scenario s = withSigmas(0.1);
  RiskLevel scale;
  scale.range_scale = 1.25;
  for (const double x : planningScales(s, scale)) EXPECT_EQ(x, 1.25);
  RiskLevel risk;
  risk.max_risk = 0.05;
  const auto scales = planningScales(s, risk);
  int k = 0;
  for (const auto& z : s.zones) k += z.rangeSigma() > 0 ? 1 : 0;
  const double z = geometry::standardNormalUpperQuantile(1.0 - std::pow(0.95, 1.0 / k));
  for (std::size_t i = 0; i < s.zones.size(); ++i) {
    if (s.zones[i].rangeSigma() > 0) {
      EXPECT_NEAR(scales[i], (1.0 + 0.1 * z) * (1.0 + kMaxRiskScaleInflation), 1e-12);
    } else {
      EXPECT_EQ(scales[i], 1.0);
    }
  }
  // The product bound at the planning scales is exactly 1 - max_risk (up to the inflation).
  double prod = 1.0;
  for (std::size_t i = 0; i < s.zones.size(); ++i) {
    if (s.zones[i].rangeSigma() > 0) prod *= geometry::standardNormalCdf((scales[i] - 1.0) / 0.1);
  }
  EXPECT_GE(prod, 0.95);
  EXPECT_LT(prod, 0.9501);
  RiskLevel bad;
  for (const double v : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
    bad.range_scale = v;
    EXPECT_THROW(planningScales(s, bad), InputError);
  }
  bad.range_scale = 1.0;
  for (const double v : {0.0, 1.0, -0.5, 2.0, std::nan("")}) {
    bad.max_risk = v;
    EXPECT_THROW(planningScales(s, bad), InputError);
  }
  bad.max_risk = 0.05;
  try {
    planningScales(geometry::defaultScenario(), bad, "<argument>", "--range-scale", "--max-risk");
    FAIL() << "no uncertain zone must be refused";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--max-risk");
    EXPECT_NE(e.reason().find("range_sigma"), std::string::npos);
  }
}

TEST(RiskLevel, MaxRiskPlanMeetsItsBoundAndTheRiskBlockRoundTrips) {
  const geometry::Scenario s = withSigmas(0.1);
  RiskLevel level;
  level.max_risk = 0.05;
  const geometry::Scenario planning = geometry::scaleZoneRanges(s, planningScales(s, level));
  const geometry::AnalyticChecker checker(planning.zones, planning.domain);
  PlanOptions opt;
  opt.planner = "connect-rrtstar";
  opt.iterations = 2000;
  const PlanResult result = planPath(planning, checker, opt);
  ASSERT_TRUE(result.solved) << result.message;
  const PathRecord record = makePathRecord(result, s, opt, level);
  ASSERT_TRUE(record.risk.has_value());
  ASSERT_TRUE(record.risk->engagement_probability.has_value());
  EXPECT_LE(*record.risk->engagement_probability, 0.05);
  EXPECT_GT(record.risk->margin, 1.0);
  ASSERT_EQ(record.max_risk, 0.05);
  const PathRecord back = parsePathRecord(pathRecordToJson(record), "<memory>");
  ASSERT_TRUE(back.risk.has_value());
  EXPECT_EQ(back.risk->margin, record.risk->margin);
  EXPECT_EQ(back.risk->zone_margins, record.risk->zone_margins);
  EXPECT_EQ(back.risk->engagement_probability, record.risk->engagement_probability);
  EXPECT_EQ(back.max_risk, 0.05);
  EXPECT_EQ(pathRecordToJson(back), pathRecordToJson(record));
}

TEST(RiskLevel, APathAboveTheBoundIsNeverReturned) {
  // A path planned against the nominal zones, recorded as if planned for a bound it misses.
  const geometry::Scenario s = withSigmas(0.1);
  const geometry::AnalyticChecker checker(s.zones, s.domain);
  PlanOptions opt;
  opt.planner = "rrtstar";
  opt.iterations = 1500;
  PlanResult result = planPath(s, checker, opt);
  ASSERT_TRUE(result.solved) << result.message;
  RiskLevel level;
  level.max_risk = 1e-300;
  const PathRecord record = makeRiskLevelRecord(result, s, opt, level);
  EXPECT_FALSE(result.solved);
  EXPECT_NE(result.message.find("exceeds max_risk"), std::string::npos) << result.message;
  EXPECT_EQ(record.status, "no_solution");
  EXPECT_FALSE(record.risk.has_value());
}

TEST(RiskLevel, BadRiskBlocksAreRejected) {
  const std::string head = R"({"status": "solved", "start": [0,0,0], "turn_radius": 0.1, "segments": [])";
  for (const auto& [tail, field] : std::vector<std::pair<std::string, std::string>>{
           {R"(, "risk": {"margin": -1, "zone_margins": []}})", "risk.margin"},
           {R"(, "risk": {"zone_margins": []}})", "risk"},
           {R"(, "risk": {"margin": 1, "zone_margins": [1, "x"]}})", "risk.zone_margins[1]"},
           {R"(, "risk": {"margin": 1, "zone_margins": [], "engagement_probability": 1.5}})", "risk.engagement_probability"},
           {R"(, "risk": {"margin": 1, "zone_margins": [], "extra": 1}})", "risk.extra"},
           {R"(, "range_scale": 0})", "range_scale"},
           {R"(, "max_risk": 1})", "max_risk"}}) {
    try {
      parsePathRecord(head + tail, "p.json");
      ADD_FAILURE() << tail;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << tail << ": " << e.what();
    }
  }
}
