// The Dubins solver's fast sine/cosine and arctangent (geometry/src/fast_trig.h) against libm,
// at the error bounds its header states.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "ezlift/geometry/angle.h"
#include "fast_trig.h"
#include "test_case_count.h"

using namespace ezlift::geometry;
using ezlift::test::caseCount;

namespace {

void expectSinCos(double x, double tolerance) {
  double s = 0.0, c = 0.0;
  detail::sinCos(x, s, c);
  EXPECT_NEAR(s, std::sin(x), tolerance) << x;
  EXPECT_NEAR(c, std::cos(x), tolerance) << x;
}

}  // namespace

TEST(FastTrig, SinCosMatchesLibmOnRandomArguments) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> near(-30.0, 30.0);
  for (int i = 0; i < caseCount(500'000); ++i) expectSinCos(near(rng), 1.2e-16);
  std::uniform_real_distribution<double> far(-1e6, 1e6);  // beyond 1e5: libm itself
  for (int i = 0; i < caseCount(100'000); ++i) expectSinCos(far(rng), 1e-15);
}

TEST(FastTrig, SinCosAcrossTheWholePolynomialRange) {
  // The analytic state check charges 4e-16 for sinCos at any heading below kFastTrigMaxArg.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> wide(-detail::kFastTrigMaxArg, detail::kFastTrigMaxArg);
  std::uniform_int_distribution<int> quadrant(-40000, 40000);
  std::uniform_real_distribution<double> tiny(-1e-9, 1e-9);
  for (int i = 0; i < caseCount(400'000); ++i) {
    switch (i % 3) {
      case 0: expectSinCos(wide(rng), 4e-16); break;
      case 1: expectSinCos(quadrant(rng) * (kPi / 2) + tiny(rng), 4e-16); break;  // the reduction's seams
      default: expectSinCos(quadrant(rng) * (kPi / 4) * (1 + tiny(rng)), 4e-16);  // the polynomials' ends
    }
  }
}

TEST(FastTrig, SinCosAtReductionBoundariesAndSpecialValues) {
  for (int k = -40; k <= 40; ++k) {
    const double x = k * (kPi / 4.0);
    for (double dx : {0.0, 1e-15, -1e-15}) expectSinCos(x + dx, 1.2e-16);
  }
  double s = 1.0, c = 0.0;
  detail::sinCos(-0.0, s, c);
  EXPECT_EQ(c, 1.0);
  EXPECT_EQ(s, 0.0);  // the sign of a zero sine is not kept (the solver uses magnitudes)
  detail::sinCos(std::numeric_limits<double>::quiet_NaN(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

TEST(FastTrig, Atan2MatchesLibmAcrossMagnitudesAndSigns) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 30);
  for (int i = 0; i < caseCount(500'000); ++i) {
    const double y = mantissa(rng) * std::pow(10.0, exponent(rng));
    const double x = mantissa(rng) * std::pow(10.0, exponent(rng));
    ASSERT_NEAR(detail::fastAtan2(y, x), std::atan2(y, x), 4.5e-16) << y << ", " << x;
  }
  for (double y : {0.0, -0.0, 1.0, -1.0}) {
    for (double x : {0.0, -0.0, 1.0, -1.0}) {
      EXPECT_EQ(detail::fastAtan2(y, x), std::atan2(y, x)) << y << ", " << x;
    }
  }
}

TEST(FastTrig, PickSelectsWithoutBranching) {
  EXPECT_EQ(detail::pick(true, 1.5, -2.0), 1.5);
  EXPECT_EQ(detail::pick(false, 1.5, -2.0), -2.0);
  EXPECT_TRUE(std::signbit(detail::pick(true, -0.0, 0.0)));
}

// angle.h's inline paths (used by the Dubins solver) against the fmod-based definitions.
TEST(FastTrig, WrapToTwoPiFastPathIsBitwiseFmod) {
  const auto by_fmod = [](double a) {
    double r = std::fmod(a, kTwoPi);
    if (r < 0.0) r += kTwoPi;
    return r >= kTwoPi ? 0.0 : r;
  };
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> around(-2.5 * kTwoPi, 2.5 * kTwoPi);
  for (int i = 0; i < caseCount(300'000); ++i) {
    const double a = around(rng);
    ASSERT_EQ(wrapToTwoPi(a), by_fmod(a)) << a;
  }
  for (double a : {-kTwoPi, std::nextafter(-kTwoPi, 0.0), -1e-18, -0.0, 0.0, kTwoPi,
                   std::nextafter(kTwoPi, 0.0), 2.0 * kTwoPi, std::nextafter(2.0 * kTwoPi, 0.0)}) {
    EXPECT_EQ(wrapToTwoPi(a), by_fmod(a)) << a;
  }
}

TEST(FastTrig, ApproximateWrapsAgreeWithExactToRounding) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> small(-900.0, 900.0);
  for (int i = 0; i < caseCount(300'000); ++i) {
    const double d = small(rng);
    const double w = wrapToPiFast(d);
    ASSERT_LE(std::abs(w), kPi + 1e-12) << d;
    ASSERT_NEAR(std::abs(angleDifference(w, wrapToPi(d))), 0.0, 1e-12) << d;
    const double a = small(rng), b = small(rng);
    ASSERT_NEAR(absAngleDifferenceFast(a, b), std::abs(angleDifference(a, b)), 1e-12) << a << " " << b;
  }
  EXPECT_EQ(wrapToPiFast(1e4), wrapToPi(1e4));
  EXPECT_TRUE(std::isnan(wrapToPiFast(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_EQ(absAngleDifferenceFast(0.0, 1e12), std::abs(angleDifference(0.0, 1e12)));
}
