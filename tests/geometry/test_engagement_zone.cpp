#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/cardioid_range.h"
#include "ezlift/geometry/engagement_zone.h"

using namespace ezlift::geometry;

TEST(CardioidRange, PaperFormula) {
  CardioidRange r(0.15);
  EXPECT_DOUBLE_EQ(r.range(0.0), 0.0);       // flying straight away: the cusp
  EXPECT_DOUBLE_EQ(r.range(kPi), 0.15);      // flying straight at the centre
  EXPECT_NEAR(r.range(kPi / 2), 0.075, 1e-15);
  CardioidRange with_min(0.15, 0.05);
  EXPECT_DOUBLE_EQ(with_min.range(0.0), 0.05);
  EXPECT_DOUBLE_EQ(with_min.range(kPi), 0.15);
  EXPECT_THROW(CardioidRange(0.1, 0.2), std::invalid_argument);
  EXPECT_THROW(CardioidRange(-0.1), std::invalid_argument);
  EXPECT_THROW(CardioidRange(NAN), std::invalid_argument);
}

TEST(CardioidRange, BoundsHold) {
  CardioidRange r(0.15, 0.02);
  for (int i = 0; i <= 10000; ++i) {
    const double a = -10.0 + 20.0 * i / 10000.0;
    EXPECT_LE(std::abs(r.rangeDerivative(a)), r.slopeBound() + 1e-15);
    const double h = 1e-4;
    const double second = (r.range(a + h) - 2 * r.range(a) + r.range(a - h)) / (h * h);
    EXPECT_LE(std::abs(second), r.curvatureBound() + 1e-6);
    EXPECT_NEAR(r.rangeDerivative(a), (r.range(a + h) - r.range(a - h)) / (2 * h), 1e-8);
  }
}

TEST(EngagementZone, PaperConstraintAndSign) {
  const auto z = EngagementZone::cardioid({0.5, 0.5}, 0.15);
  // Aircraft 0.1 to the east of the centre.
  // Flying west (towards the centre): ψ − λ = π, ρ = 0.15 > 0.1: threatened.
  EXPECT_TRUE(z.contains({0.6, 0.5, kPi}));
  EXPECT_NEAR(z.constraint({0.6, 0.5, kPi}), 0.05, 1e-15);
  // Flying east (away): ρ = 0, not threatened.
  EXPECT_FALSE(z.contains({0.6, 0.5, 0.0}));
  // Flying north: ψ − λ = π/2, ρ = 0.075 < 0.1.
  EXPECT_FALSE(z.contains({0.6, 0.5, kPi / 2}));
  EXPECT_TRUE(z.contains({0.56, 0.5, kPi / 2}));
  // Periodic heading.
  EXPECT_EQ(z.contains({0.6, 0.5, kPi + 10 * kTwoPi}), z.contains({0.6, 0.5, kPi}));
  // Outside the conservative disc nothing is threatened.
  EXPECT_FALSE(z.contains({0.5 + 0.1500001, 0.5, kPi}));
}

TEST(EngagementZone, CentreAndCusp) {
  const auto z = EngagementZone::cardioid({0.0, 0.0}, 0.15);
  for (double psi : {0.0, 1.0, kPi, 5.0}) {
    EXPECT_TRUE(z.contains({0.0, 0.0, psi}));  // the centre is always inside the closed solid
    EXPECT_EQ(z.scaledClearance({0.0, 0.0, psi}), 0.0);
  }
  // Arbitrarily close to the centre straight ahead of the heading: ρ ≈ 0 < d, free.
  EXPECT_FALSE(z.contains({1e-9, 0.0, 0.0}));
  // Arbitrarily close behind: threatened.
  EXPECT_TRUE(z.contains({-1e-9, 0.0, 0.0}));
}

TEST(EngagementZone, ScaledClearanceSignMatchesContains) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.2, 0.2), h(-10, 10);
  const auto z = EngagementZone::cardioid({0.0, 0.0}, 0.15, 0.01);
  for (int i = 0; i < 100000; ++i) {
    const LiftedState s{u(rng), u(rng), h(rng)};
    EXPECT_EQ(z.contains(s), z.scaledClearance(s) <= 0.0);
    EXPECT_EQ(z.contains(s), z.constraint(s) >= 0.0);
  }
}

TEST(EngagementZone, RotatesWithHeading) {
  // The cross-section on heading plane ψ is the ψ = 0 cross-section rotated by ψ.
  const auto z = EngagementZone::cardioid({0.2, -0.3}, 0.15);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.16, 0.16), h(0, kTwoPi);
  for (int i = 0; i < 20000; ++i) {
    const double x = u(rng), y = u(rng), psi = h(rng);
    const double c = std::cos(psi), s = std::sin(psi);
    const LiftedState base{0.2 + x, -0.3 + y, 0.0};
    const LiftedState rotated{0.2 + c * x - s * y, -0.3 + s * x + c * y, psi};
    EXPECT_NEAR(z.constraint(base), z.constraint(rotated), 1e-12);
  }
}

TEST(RangeModel, SameRangeFunctionComparesNameAndParameters) {
  const CardioidRange a(0.15), b(0.15, 0.0), c(0.15, 0.01), d(0.2);
  EXPECT_TRUE(sameRangeFunction(a, a));
  EXPECT_TRUE(sameRangeFunction(a, b));
  EXPECT_FALSE(sameRangeFunction(a, c));
  EXPECT_FALSE(sameRangeFunction(a, d));
  // A model that does not publish its parameters is the same only as itself.
  struct Opaque final : RangeModel {
    double range(double) const override { return 0.15; }
    double rangeDerivative(double) const override { return 0.0; }
    double maxRange() const override { return 0.15; }
    double minRange() const override { return 0.15; }
    double slopeBound() const override { return 0.0; }
    double curvatureBound() const override { return 0.0; }
    std::string name() const override { return "opaque"; }
  };
  const Opaque o1, o2;
  EXPECT_TRUE(sameRangeFunction(o1, o1));
  EXPECT_FALSE(sameRangeFunction(o1, o2));
}
