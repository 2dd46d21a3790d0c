#include <cmath>

#include <gtest/gtest.h>

#include "ezlift/geometry/angle.h"

using namespace ezlift::geometry;

TEST(Angle, WrapToTwoPiRange) {
  for (double a : {-1e6, -7.0, -kTwoPi, -1e-300, 0.0, 1e-300, 3.0, kTwoPi, 1e6}) {
    const double w = wrapToTwoPi(a);
    EXPECT_GE(w, 0.0) << a;
    EXPECT_LT(w, kTwoPi) << a;
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-9);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-9);
  }
  EXPECT_EQ(wrapToTwoPi(kTwoPi), 0.0);
  EXPECT_EQ(wrapToTwoPi(-1e-18), 0.0);  // rounds to 2π, must not be returned
}

TEST(Angle, WrapToPiRange) {
  EXPECT_DOUBLE_EQ(wrapToPi(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrapToPi(-kPi), kPi);
  EXPECT_NEAR(wrapToPi(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(angleDifference(0.1, kTwoPi - 0.1), -0.2, 1e-12);
}

TEST(Angle, NonFinitePassThrough) {
  EXPECT_TRUE(std::isnan(wrapToTwoPi(NAN)));
  EXPECT_TRUE(std::isinf(wrapToPi(INFINITY)));
}
