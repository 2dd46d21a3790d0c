#include "ezlift/geometry/angle.h"

#include <cmath>

namespace ezlift::geometry {

double detail::wrapToTwoPiSlow(double angle_rad) {
  if (!std::isfinite(angle_rad)) return angle_rad;
  double a = std::fmod(angle_rad, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  // fmod of a tiny negative number plus 2π can round to exactly 2π.
  if (a >= kTwoPi) a = 0.0;
  return a;
}

double wrapToPi(double angle_rad) {
  if (!std::isfinite(angle_rad)) return angle_rad;
  double a = wrapToTwoPi(angle_rad);
  if (a > kPi) a -= kTwoPi;
  return a;
}

double angleDifference(double from_rad, double to_rad) { return wrapToPi(to_rad - from_rad); }

}  // namespace ezlift::geometry
