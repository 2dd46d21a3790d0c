#include "ezlift/geometry/normal_distribution.h"

#include <cmath>
#include <stdexcept>

#include "ezlift/geometry/angle.h"

namespace ezlift::geometry {
namespace {
constexpr double kSqrt1_2 = 0.70710678118654752440;
/// P(Z > x) = erfc(x/√2)/2: full relative accuracy in the upper tail.
double upperTail(double x) { return 0.5 * std::erfc(x * kSqrt1_2); }
}  // namespace

double standardNormalCdf(double x) { return upperTail(-x); }

double logStandardNormalCdf(double x) {
  if (std::isnan(x)) return x;
  if (x > 0.0) return std::log1p(-upperTail(x));
  if (x > -37.0) return std::log(upperTail(-x));
  // Beyond -37 erfc underflows: the asymptotic series of Mills' ratio,
  // Φ(x) = φ(x)/|x| · (1 − 1/x² + 3/x⁴ − …), to well below double precision here.
  const double x2 = x * x;
  const double series = 1.0 - 1.0 / x2 + 3.0 / (x2 * x2) - 15.0 / (x2 * x2 * x2);
  return -0.5 * x2 - std::log(-x) - 0.5 * std::log(kTwoPi) + std::log(series);
}

double standardNormalUpperQuantile(double q) {
  if (!(q > 0.0 && q < 1.0)) {
    throw std::invalid_argument("standardNormalUpperQuantile: need 0 < q < 1");
  }
  // upperTail is strictly decreasing; bisection on [-40, 40] (upperTail(40) ~ 4e-350 < any
  // double q, upperTail(-40) rounds to 1 > q) converges to the nearest doubles.
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200 && hi - lo > 0.0; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    if (upperTail(mid) > q) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace ezlift::geometry
