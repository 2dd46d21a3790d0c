// The BEZ and table range models (issue 16): each against a brute-force evaluation of its
// defining formula, its proven bounds against dense sampling, the BEZ against its disc picture,
// a table sampled from the cardioid against the cardioid, and the certified analytic motion
// checks (which use only the slope bound, so they hold for the table's kinks) against dense
// sampling on every model.
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/bez_range.h"
#include "ezlift/geometry/cardioid_range.h"
#include "ezlift/geometry/table_range.h"

using namespace ezlift::geometry;

namespace {

// ρ by bisection on the BEZ's definition: the aircraft at distance d along the line of sight,
// heading at relative angle α, is engaged iff |d·(cos λ, sin λ) + μR(cos ψ, sin ψ)| ≤ R + r.
// In the frame λ = 0: |(d + μR cos α, μR sin α)| ≤ R + r, which holds for d in [0, ρ(α)].
double bezBisection(double big_r, double mu, double r, double alpha) {
  const auto engaged = [&](double d) {
    return std::hypot(d + mu * big_r * std::cos(alpha), mu * big_r * std::sin(alpha)) <= big_r + r;
  };
  double lo = 0.0, hi = 2.0 * (big_r + r) + 1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (engaged(mid) ? lo : hi) = mid;
  }
  return lo;
}

// The table's definition, evaluated directly: fold α into [0, π], then interpolate.
double tableBrute(const std::vector<double>& v, double alpha) {
  double a = std::fmod(std::abs(alpha), 2.0 * kPi);
  if (a > kPi) a = 2.0 * kPi - a;
  const double x = a * static_cast<double>(v.size() - 1) / kPi;
  const std::size_t i = std::min(static_cast<std::size_t>(x), v.size() - 2);
  return v[i] + (x - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

// Sampled sup |ρ'| and sup |ρ''| (second differences at step h).
void expectBoundsHold(const RangeModel& m, bool smooth) {
  SCOPED_TRACE(m.name());
  const int n = 100000;
  const double h = 1e-4;
  double max_slope = 0.0;
  for (int i = 0; i < n; ++i) {
    const double a = -kPi + kTwoPi * (i + 0.37) / n;
    const double v = m.range(a);
    ASSERT_GE(v, m.minRange() - 1e-15);
    ASSERT_LE(v, m.maxRange() + 1e-15);
    EXPECT_NEAR(v, m.range(-a), 1e-14 * (1 + m.slopeBound()));               // even (to rounding)
    EXPECT_NEAR(v, m.range(a + kTwoPi), 1e-14 * (1 + m.slopeBound()));         // periodic
    EXPECT_NEAR(v, m.rangeAt(std::cos(a), std::sin(a)), 1e-14 * (1 + m.slopeBound()));
    const double fd = (m.range(a + h) - m.range(a - h)) / (2 * h);
    max_slope = std::max(max_slope, std::abs(fd));
    ASSERT_LE(std::abs(fd), m.slopeBound() * (1 + 1e-9) + 1e-12) << a;
    ASSERT_LE(std::abs(m.rangeDerivative(a)), m.slopeBound()) << a;
    if (smooth) {
      EXPECT_NEAR(m.rangeDerivative(a), fd, 1e-6) << a;
      const double second = (m.range(a + h) - 2 * v + m.range(a - h)) / (h * h);
      ASSERT_LE(std::abs(second), m.curvatureBound() + 1e-5) << a;
    }
  }
  // The bounds are not wildly loose (the BEZ's closed form is within 1.6x even at μ = 0.95).
  EXPECT_LE(m.slopeBound(), 1.6 * max_slope + 1e-15);
}

// max over the grid windows [j·step, (j + 1)·step] (the contract's nodes) of |ρ − Iρ|, densely
// sampled, must not exceed the bound.
void expectInterpolationBound(const RangeModel& m, double step) {
  SCOPED_TRACE(m.name() + " step " + std::to_string(step));
  std::mt19937_64 rng(3);
  const int windows = static_cast<int>(std::ceil(kTwoPi / step));
  std::uniform_int_distribution<int> u(-2 * windows, 2 * windows);
  const double bound = m.interpolationErrorBound(step);
  double worst = 0.0;
  for (int w = 0; w < 4000; ++w) {
    const int j = w < windows ? w : u(rng);
    const double a = j * step, fa = m.range(a), fb = m.range((j + 1) * step);
    for (int k = 1; k < 64; ++k) {
      const double t = k / 64.0;
      worst = std::max(worst, std::abs(m.range(a + t * step) - ((1 - t) * fa + t * fb)));
    }
  }
  EXPECT_LE(worst, bound * (1 + 1e-12) + 1e-16);
  std::printf("[%s] step %.4f: sampled interpolation error %.3g, bound %.3g\n", m.name().c_str(), step, worst, bound);
}

std::vector<double> randomTable(std::mt19937_64& rng, int k, double scale) {
  std::uniform_real_distribution<double> u(0.0, scale);
  std::vector<double> v(static_cast<std::size_t>(k));
  for (auto& x : v) x = u(rng);
  return v;
}

}  // namespace

TEST(BezRange, MatchesItsDefinition) {
  for (const auto& p : {std::array<double, 3>{0.1, 0.5, 0.02}, {0.1, 0.5, 0.0}, {1.0, 0.95, 0.0}, {0.2, 0.05, 0.3}}) {
    const BezRange m(p[0], p[1], p[2]);
    const double a = p[1] * p[0], b = p[0] + p[2];
    EXPECT_NEAR(m.range(0.0), p[0] * (1 - p[1]) + p[2], 1e-15);  // flying straight away
    EXPECT_NEAR(m.range(kPi), p[0] * (1 + p[1]) + p[2], 1e-15);  // flying at the pursuer
    EXPECT_EQ(m.maxRange(), b + a);
    EXPECT_EQ(m.minRange(), b - a);
    for (int i = 0; i <= 720; ++i) {
      const double alpha = -kPi + kTwoPi * i / 720;
      EXPECT_NEAR(m.range(alpha), bezBisection(p[0], p[1], p[2], alpha), 1e-13) << alpha;
      EXPECT_NEAR(m.range(alpha), -a * std::cos(alpha) + std::sqrt(b * b - a * a * std::sin(alpha) * std::sin(alpha)), 1e-15);
    }
    expectBoundsHold(m, true);
    EXPECT_EQ(m.name(), "bez");
    EXPECT_EQ(m.shapeParameters(), (std::vector<double>{p[0], p[1], p[2]}));
  }
  EXPECT_THROW(BezRange(0.0, 0.5), std::invalid_argument);
  EXPECT_THROW(BezRange(0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(BezRange(0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(BezRange(0.1, 0.5, -1e-3), std::invalid_argument);
  EXPECT_THROW(BezRange(NAN, 0.5), std::invalid_argument);
  EXPECT_THROW(BezRange(1e308, 0.9, 1e308), std::invalid_argument);
}

TEST(BezRange, ZoneIsTheDiscPicture) {
  // On the heading plane ψ the zone is the disc of radius R + r about c − μR(cos ψ, sin ψ).
  const double big_r = 0.1, mu = 0.5, r = 0.02;
  const Eigen::Vector2d c(0.4, 0.6);
  const EngagementZone z(c, std::make_shared<BezRange>(big_r, mu, r));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.25, 0.25), h(-10.0, 10.0);
  int inside = 0, checked = 0;
  for (int i = 0; i < 200000; ++i) {
    const LiftedState s{c.x() + u(rng), c.y() + u(rng), h(rng)};
    const Eigen::Vector2d q = c - mu * big_r * Eigen::Vector2d(std::cos(s.psi), std::sin(s.psi));
    const double margin = std::hypot(s.x - q.x(), s.y - q.y()) - (big_r + r);
    if (std::abs(margin) < 1e-12) continue;  // too close to call in floating point
    ++checked;
    const bool disc = margin < 0.0;
    ASSERT_EQ(z.contains(s), disc) << s.x << " " << s.y << " " << s.psi << " margin " << margin;
    inside += disc;
  }
  EXPECT_GT(inside, 10000);
  EXPECT_GT(checked, 199000);
}

TEST(TableRange, MatchesItsDefinition) {
  std::mt19937_64 rng(9);
  for (int k : {2, 3, 7, 64, 1001}) {
    const std::vector<double> v = randomTable(rng, k, 0.2);
    const TableRange m(v);
    SCOPED_TRACE(k);
    for (int i = 0; i < k; ++i) EXPECT_NEAR(m.range(kPi * i / (k - 1)), v[static_cast<std::size_t>(i)], 1e-14 * (1 + m.slopeBound())) << i;
    std::uniform_real_distribution<double> a(-20.0, 20.0);
    for (int i = 0; i < 20000; ++i) {
      const double alpha = a(rng);
      ASSERT_NEAR(m.range(alpha), tableBrute(v, alpha), 1e-13 * (1 + m.slopeBound())) << alpha;
    }
    EXPECT_EQ(m.maxRange(), *std::max_element(v.begin(), v.end()));
    EXPECT_EQ(m.minRange(), *std::min_element(v.begin(), v.end()));
    double slope = 0.0;
    for (int i = 0; i + 1 < k; ++i) slope = std::max(slope, std::abs(v[i + 1] - v[i]) * (k - 1) / kPi);
    EXPECT_NEAR(m.slopeBound(), slope, 1e-9 * slope);
    EXPECT_GE(m.slopeBound(), slope);
    EXPECT_TRUE(std::isinf(m.curvatureBound()));  // kinks: no curvature bound
    expectBoundsHold(m, false);
    EXPECT_EQ(m.shapeParameters(), v);
  }
  EXPECT_THROW(TableRange({0.1}), std::invalid_argument);
  EXPECT_THROW(TableRange({0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(TableRange({0.1, -0.1}), std::invalid_argument);
  EXPECT_THROW(TableRange({0.1, NAN}), std::invalid_argument);
  EXPECT_THROW(TableRange(std::vector<double>(kMaxTableRangeSamples + 1, 0.1)), std::invalid_argument);
}

TEST(TableRange, InterpolationErrorBoundHolds) {
  // The bound the mesher charges for the table's kinks, against dense sampling, at steps below,
  // near and above the table's own spacing; and for the smooth models' default bound.
  std::mt19937_64 rng(13);
  const TableRange coarse(randomTable(rng, 5, 0.2)), fine(randomTable(rng, 90, 0.2));
  std::vector<double> card;
  for (int i = 0; i < 37; ++i) card.push_back(CardioidRange(0.15).range(kPi * i / 36));
  const TableRange sampled(card);
  for (double step : {0.01, 0.05, kPi / 36, kPi / 72, 0.1, 0.5, 1.0}) {
    expectInterpolationBound(coarse, step);
    expectInterpolationBound(fine, step);
    expectInterpolationBound(sampled, step);
    expectInterpolationBound(BezRange(0.1, 0.5, 0.02), step);
    expectInterpolationBound(BezRange(0.1, 0.95, 0.0), step);
  }
  // For the table sampled from the smooth cardioid the kink bound is of the smooth order κΔ²
  // (κΔ²/2 here: two kinks fit in one window), well below the Lipschitz-only σΔ/2.
  const double d = kTwoPi / 64;
  EXPECT_LT(sampled.interpolationErrorBound(d), 0.5 * 0.5 * sampled.slopeBound() * d);
  EXPECT_LT(sampled.interpolationErrorBound(d), 0.075 * d * d / 2 * 1.2);
}

TEST(TableRange, SampledCardioidAgreesWithinInterpolationError) {
  for (int k : {5, 19, 181}) {
    const CardioidRange card(0.15, 0.02);
    std::vector<double> v;
    for (int i = 0; i < k; ++i) v.push_back(card.range(kPi * i / (k - 1)));
    const TableRange t(v);
    const double h = kPi / (k - 1);
    const double bound = card.curvatureBound() * h * h / 8;  // |ρ − Iρ| ≤ κh²/8
    double worst = 0.0;
    for (int i = 0; i <= 100000; ++i) {
      const double a = -kPi + kTwoPi * i / 100000;
      worst = std::max(worst, std::abs(t.range(a) - card.range(a)));
    }
    EXPECT_LE(worst, bound * (1 + 1e-9));
    EXPECT_GE(worst, 0.5 * bound);  // and the bound is the right order
    EXPECT_LE(t.slopeBound(), card.slopeBound() * (1 + 1e-9));
  }
}

TEST(ZoneModels, SameRangeFunction) {
  const BezRange a(0.1, 0.5, 0.02), b(0.1, 0.5, 0.02), c(0.1, 0.5, 0.0);
  EXPECT_TRUE(sameRangeFunction(a, b));
  EXPECT_FALSE(sameRangeFunction(a, c));
  const TableRange t({0.1, 0.5, 0.02}), u({0.1, 0.5, 0.02}), w({0.1, 0.5});
  EXPECT_TRUE(sameRangeFunction(t, u));
  EXPECT_FALSE(sameRangeFunction(t, w));
  EXPECT_FALSE(sameRangeFunction(t, a));  // same numbers, other family
}

TEST(ZoneModels, CertifiedMotionChecksNeverMissOnEveryModel) {
  // firstThreatArcLength uses only slopeBound (G = d² − dρ is Lipschitz whenever ρ is), so it is
  // sound for the table's kinks; pieceAvoidsZone gives the same verdict. Dense sampling must never find a threat it missed, and every
  // reported hit must be within the tolerance of the zone.
  std::mt19937_64 rng(21);
  std::vector<EngagementZone> zones = {
      EngagementZone({0, 0}, std::make_shared<BezRange>(0.1, 0.5, 0.02)),
      EngagementZone({0, 0}, std::make_shared<BezRange>(0.1, 0.95, 0.0)),
      EngagementZone({0, 0}, std::make_shared<TableRange>(std::vector<double>{0.0, 0.15})),
      EngagementZone({0, 0}, std::make_shared<TableRange>(randomTable(rng, 6, 0.25))),  // sharp kinks
      EngagementZone({0, 0}, std::make_shared<TableRange>(std::vector<double>{0.2, 0.0, 0.2, 0.0, 0.2})),
  };
  std::uniform_real_distribution<double> u(-0.35, 0.35), h(-kTwoPi, 2 * kTwoPi), len(0.0, 0.5);
  std::uniform_int_distribution<int> t(0, 2);
  int hits = 0, frees = 0;
  for (int i = 0; i < 12000; ++i) {
    const auto& z = zones[static_cast<std::size_t>(i) % zones.size()];
    MotionPiece p;
    p.start = {u(rng), u(rng), h(rng)};
    p.turn = static_cast<Turn>(t(rng));
    p.length = len(rng);
    p.turn_radius = 0.1;
    const double certified = firstThreatArcLength(p, z);
    ASSERT_EQ(pieceAvoidsZone(p, z), certified < 0.0) << z.range().name() << ": the yes/no answer differs";
    double sampled = -1.0;
    for (int k = 0; k <= 1500 && sampled < 0.0; ++k) {
      const double s = p.length * k / 1500;
      if (z.contains(p.stateAt(s))) sampled = s;
    }
    if (sampled >= 0.0) {
      ASSERT_GE(certified, 0.0) << z.range().name() << ": missed a threat at s = " << sampled;
      ASSERT_LE(certified, sampled + 1e-12);
      ++hits;
    } else {
      ++frees;
    }
    if (certified >= 0.0) {
      EXPECT_LE(z.scaledClearance(p.stateAt(certified)), AnalyticCheckOptions{}.tolerance * z.maxRange() + 1e-15);
    }
  }
  EXPECT_GT(hits, 2000);
  EXPECT_GT(frees, 2000);
}

TEST(ZoneModels, AnalyticCheckerMixesModels) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0), h(0.0, kTwoPi);
  std::vector<EngagementZone> zones;
  for (int i = 0; i < 30; ++i) {
    const Eigen::Vector2d c(u(rng), u(rng));
    if (i % 3 == 0) zones.push_back(EngagementZone::cardioid(c, 0.15));
    if (i % 3 == 1) zones.emplace_back(c, std::make_shared<BezRange>(0.1, 0.5, 0.02));
    if (i % 3 == 2) zones.emplace_back(c, std::make_shared<TableRange>(randomTable(rng, 9, 0.15)));
  }
  const AnalyticChecker checker(zones, Domain{});
  int hits = 0;
  for (int i = 0; i < 50000; ++i) {
    const LiftedState s{u(rng), u(rng), h(rng)};
    bool brute = false;
    for (const auto& z : zones) {
      const double d = z.distance(s);
      brute = brute || d == 0.0 || d <= z.range().range(s.psi - z.lineOfSightAngle(s));
    }
    ASSERT_EQ(!checker.checkState(s).free, brute);
    hits += brute;
  }
  EXPECT_GT(hits, 1000);
}
