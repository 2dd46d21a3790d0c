// Path margins and engagement probabilities (path_risk.h) against brute force, against a
// Monte Carlo over sampled ranges, and on the cases with exact answers.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "ezlift/geometry/analytic_piece_check.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/bez_range.h"
#include "ezlift/geometry/cardioid_range.h"
#include "ezlift/geometry/table_range.h"
#include "ezlift/geometry/normal_distribution.h"
#include "ezlift/geometry/path_risk.h"
#include "ezlift/geometry/scaled_range.h"
#include "test_case_count.h"

using namespace ezlift::geometry;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

ControlPath randomPath(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ControlPath p;
  p.start = {0.2 + 0.6 * u(rng), 0.2 + 0.6 * u(rng), -kPi + 2 * kPi * u(rng)};
  p.turn_radius = 0.1;
  const int n = 1 + static_cast<int>(u(rng) * 4);
  for (int k = 0; k < n; ++k) {
    const double t = u(rng);
    p.append(t < 0.33 ? Turn::Left : (t < 0.66 ? Turn::Right : Turn::Straight), 0.05 + 0.3 * u(rng));
  }
  return p;
}

/// min d/ρ over a dense sampling, refined around the best sample: an upper bound on m_i that is
/// close to it.
double bruteForceMargin(const ControlPath& path, const EngagementZone& zone) {
  const auto pieces = path.pieces();
  double best = kInf;
  for (const MotionPiece& p : pieces) {
    const int n = 4000;
    int best_k = -1;
    double piece_best = kInf;
    auto f = [&](double s) {
      const LiftedState st = p.stateAt(s);
      const double d = zone.distance(st), rho = zone.threatRange(st);
      return d == 0.0 ? 0.0 : (rho > 0.0 ? d / rho : kInf);
    };
    for (int k = 0; k <= n; ++k) {
      const double v = f(p.length * k / n);
      if (v < piece_best) { piece_best = v; best_k = k; }
    }
    // Golden-section refinement in the bracket around the best sample.
    double a = p.length * std::max(0, best_k - 1) / n, b = p.length * std::min(n, best_k + 1) / n;
    for (int it = 0; it < 100; ++it) {
      const double m1 = a + (b - a) * 0.381966, m2 = a + (b - a) * 0.618034;
      if (f(m1) < f(m2)) b = m2; else a = m1;
    }
    piece_best = std::min(piece_best, f(0.5 * (a + b)));
    best = std::min(best, piece_best);
  }
  return best;
}
}  // namespace

TEST(NormalDistribution, CdfAndQuantile) {
  EXPECT_DOUBLE_EQ(standardNormalCdf(0.0), 0.5);
  EXPECT_NEAR(standardNormalCdf(1.959963984540054), 0.975, 1e-15);
  EXPECT_NEAR(standardNormalUpperQuantile(0.025), 1.959963984540054, 1e-12);
  EXPECT_NEAR(standardNormalUpperQuantile(0.5), 0.0, 1e-15);
  for (const double q : {1e-300, 1e-100, 1e-20, 1e-6, 0.3, 0.9, 1.0 - 1e-12}) {
    const double z = standardNormalUpperQuantile(q);
    EXPECT_NEAR(standardNormalCdf(-z) / q, 1.0, 1e-10) << q;
  }
  EXPECT_THROW(standardNormalUpperQuantile(0.0), std::invalid_argument);
  EXPECT_THROW(standardNormalUpperQuantile(1.0), std::invalid_argument);
  // log Φ in both tails.
  EXPECT_NEAR(logStandardNormalCdf(-40.0), -804.6084420137538, 1e-9);  // below erfc's range
  EXPECT_NEAR(logStandardNormalCdf(-30.0), std::log(standardNormalCdf(-30.0)), 1e-12);
  EXPECT_NEAR(logStandardNormalCdf(10.0), -7.619853024160527e-24, 1e-36);
}

TEST(PathRisk, MarginMatchesBruteForceOnRandomPathsForEveryModel) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int near_cases = 0;
  const int cases = ezlift::test::caseCount(300);
  for (int c = 0; c < cases; ++c) {
    const ControlPath path = randomPath(rng);
    // Every zone model: cardioid (with and without r_min), BEZ, and a kinked table.
    std::shared_ptr<const RangeModel> model;
    const double r_max = 0.05 + 0.2 * u(rng);
    switch (c % 4) {
      case 0: model = std::make_shared<CardioidRange>(r_max); break;
      case 1: model = std::make_shared<CardioidRange>(r_max, 0.5 * r_max * u(rng)); break;
      case 2: model = std::make_shared<BezRange>(0.05 + 0.1 * u(rng), 0.1 + 0.8 * u(rng), 0.03 * u(rng)); break;
      default: {
        std::vector<double> ranges(2 + static_cast<int>(u(rng) * 8));
        for (double& r : ranges) r = r_max * u(rng);
        ranges.back() = r_max;
        model = std::make_shared<TableRange>(ranges);
      }
    }
    const EngagementZone zone({u(rng), u(rng)}, model);
    const MarginBracket b = zoneMargin(path.pieces(), zone);
    const double brute = bruteForceMargin(path, zone);
    ASSERT_LE(b.lower, b.upper);
    // Never an over-estimate: brute force evaluates real points, so m ≤ brute.
    ASSERT_LE(b.lower, brute * (1.0 + 1e-12)) << "case " << c;
    ASSERT_LE(b.upper, brute * (1.0 + 1e-3)) << "case " << c;  // the bracket's top is a real point too
    ASSERT_GE(b.lower, brute * (1.0 - 2e-4)) << "case " << c << " lower " << b.lower << " brute " << brute;
    if (b.lower < 3.0) {
      ++near_cases;
      EXPECT_LE(b.upper - b.lower, 1e-4 * b.lower) << "case " << c;
    }
  }
  EXPECT_GT(near_cases, cases / 5);  // the sample visits tight margins, not only far zones
}

TEST(PathRisk, ScaledZoneAtTheMarginJustTouches) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int c = 0; c < ezlift::test::caseCount(60); ++c) {
    const ControlPath path = randomPath(rng);
    const EngagementZone zone = EngagementZone::cardioid({u(rng), u(rng)}, 0.1 + 0.1 * u(rng));
    const MarginBracket b = zoneMargin(path.pieces(), zone);
    if (!std::isfinite(b.lower) || b.lower == 0.0) continue;
    bool free_below = true, hit_above = false;
    for (const MotionPiece& p : path.pieces()) {
      free_below = free_below && firstThreatArcLength(p, scaledZone(zone, b.lower * 0.999)) < 0.0;
      hit_above = hit_above || firstThreatArcLength(p, scaledZone(zone, b.upper * 1.001)) >= 0.0;
    }
    EXPECT_TRUE(free_below) << c;
    EXPECT_TRUE(hit_above) << c;
  }
}

TEST(PathRisk, ExactCases) {
  // Straight through the centre: margin 0.
  ControlPath through;
  through.start = {0.0, 0.5, 0.0};
  through.append(Turn::Straight, 1.0);
  const EngagementZone z = EngagementZone::cardioid({0.5, 0.5}, 0.15);
  EXPECT_EQ(zoneMargin(through.pieces(), z).lower, 0.0);
  // Flying straight away from a cusp cardioid along the line of sight: ρ = 0 all along, m = +∞.
  ControlPath away;
  away.start = {0.6, 0.5, 0.0};
  away.append(Turn::Straight, 0.3);
  // (The certified check gives up past its evaluation cap at huge scales: a huge lower bound
  // or +∞, never a small number.)
  EXPECT_GT(zoneMargin(away.pieces(), z).lower, 1e4);
  // Flying straight at a disc-shaped zone (r_min = r_max): m = d_min / r.
  ControlPath at;
  at.start = {0.0, 0.5, 0.0};
  at.append(Turn::Straight, 0.2);
  const EngagementZone disc = EngagementZone::cardioid({0.5, 0.5}, 0.1, 0.1);
  const MarginBracket b = zoneMargin(at.pieces(), disc);
  EXPECT_NEAR(b.lower, 3.0, 3e-4);
  EXPECT_LE(b.lower, 3.0);
  // Toward the cardioid's nose: ρ = r_max at α = π, so m = 0.3 / 0.15 = 2.
  EXPECT_NEAR(zoneMargin(at.pieces(), z).lower, 2.0, 2e-4);
  // No zones: +∞; a zone of zero range: +∞.
  Scenario empty;
  EXPECT_EQ(computePathRisk(empty, at).margin, kInf);
  EXPECT_EQ(zoneMargin(at.pieces(), EngagementZone({0.5, 0.5}, std::make_shared<CardioidRange>(0.0, 0.0))).lower, kInf);
}

TEST(PathRisk, ProbeScaleIsProvenExactly) {
  // A path free of the zone scaled by 1 reports m ≥ 1 exactly, not 1 − tolerance.
  ControlPath at;
  at.start = {0.0, 0.5, 0.0};
  at.append(Turn::Straight, 0.35 - 1e-9);
  const EngagementZone z = EngagementZone::cardioid({0.5, 0.5}, 0.15);  // nose at x = 0.35
  const MarginBracket b = zoneMargin(at.pieces(), z, {}, 1.0);
  EXPECT_GE(b.lower, 1.0);
  EXPECT_LT(b.lower, 1.0 + 1e-4);
}

TEST(PathRisk, EngagementProbabilityMatchesMonteCarloOverSampledRanges) {
  // Three uncertain zones beside a path; P from the margins against the fraction of sampled
  // range factors s_i ~ N(1, σ_i²) for which the certified check finds the path inside some zone.
  ControlPath path;
  path.start = {0.0, 0.5, 0.0};
  path.append(Turn::Straight, 0.3);
  path.append(Turn::Left, 0.2);
  path.append(Turn::Straight, 0.4);
  Scenario s;
  s.zones = {EngagementZone({0.4, 0.35}, std::make_shared<CardioidRange>(0.15), 0.4),
             EngagementZone({0.6, 0.9}, std::make_shared<CardioidRange>(0.15, 0.05), 0.9),
             EngagementZone({0.2, 0.8}, std::make_shared<CardioidRange>(0.1), 0.0)};
  const PathRisk risk = computePathRisk(s, path);
  ASSERT_TRUE(risk.engagement_probability.has_value());
  const double p = *risk.engagement_probability;
  EXPECT_GT(p, 0.02);
  EXPECT_LT(p, 0.98);
  std::mt19937 rng(3);
  const int samples = ezlift::test::caseCount(4000);
  int engaged = 0;
  for (int k = 0; k < samples; ++k) {
    bool hit = false;
    for (const EngagementZone& z : s.zones) {
      if (z.rangeSigma() == 0.0) continue;
      const double scale = std::normal_distribution<double>(1.0, z.rangeSigma())(rng);
      if (scale <= 0.0) continue;
      for (const MotionPiece& piece : path.pieces()) hit = hit || firstThreatArcLength(piece, scaledZone(z, scale)) >= 0.0;
    }
    engaged += hit ? 1 : 0;
  }
  const double est = static_cast<double>(engaged) / samples;
  const double se = std::sqrt(p * (1 - p) / samples);
  EXPECT_NEAR(est, p, 4.5 * se) << "P " << p << " Monte Carlo " << est;
  // The zone with σ = 0 does not enter P; its margin is still reported.
  EXPECT_GT(risk.zone_margins[2], 1.0);
  EXPECT_EQ(risk.margin, *std::min_element(risk.zone_margins.begin(), risk.zone_margins.end()));
}

TEST(PathRisk, ProbabilityKeepsTinyValues) {
  EXPECT_NEAR(engagementProbability({2.0}, {0.1}), standardNormalCdf(-10.0), 1e-35);
  EXPECT_EQ(engagementProbability({kInf, 3.0}, {0.1, 0.0}), 0.0);
  EXPECT_NEAR(engagementProbability({1.0, 1.0}, {0.1, 0.3}), 0.75, 1e-15);
}

TEST(ScaledRange, ScalesValuesAndBounds) {
  auto base = std::make_shared<CardioidRange>(0.2, 0.05);
  const ScaledRange r(base, 1.5);
  EXPECT_DOUBLE_EQ(r.range(1.0), 1.5 * base->range(1.0));
  EXPECT_DOUBLE_EQ(r.maxRange(), 0.3);
  EXPECT_DOUBLE_EQ(r.slopeBound(), 1.5 * base->slopeBound());
  EXPECT_TRUE(sameRangeFunction(r, ScaledRange(std::make_shared<CardioidRange>(0.2, 0.05), 1.5)));
  EXPECT_FALSE(sameRangeFunction(r, *base));
  EXPECT_THROW(ScaledRange(base, 0.0), std::invalid_argument);
  EXPECT_THROW(ScaledRange(base, std::nan("")), std::invalid_argument);
  EXPECT_THROW(EngagementZone({0, 0}, base, -0.1), std::invalid_argument);
}
