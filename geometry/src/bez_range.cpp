#include "ezlift/geometry/bez_range.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ezlift::geometry {

BezRange::BezRange(double pursuer_range, double speed_ratio, double capture_radius)
    : pursuer_range_(pursuer_range), speed_ratio_(speed_ratio), capture_radius_(capture_radius) {
  if (!std::isfinite(pursuer_range) || !(pursuer_range > 0.0)) {
    throw std::invalid_argument("BezRange: pursuer_range must be finite and > 0");
  }
  if (!std::isfinite(speed_ratio) || !(speed_ratio > 0.0) || !(speed_ratio < 1.0)) {
    throw std::invalid_argument("BezRange: speed_ratio must lie in (0, 1)");
  }
  if (!std::isfinite(capture_radius) || !(capture_radius >= 0.0)) {
    throw std::invalid_argument("BezRange: capture_radius must be finite and >= 0");
  }
  a_ = speed_ratio * pursuer_range;
  b_ = pursuer_range + capture_radius;
  if (!std::isfinite(b_ + a_)) throw std::invalid_argument("BezRange: R(1 + μ) + r overflows a double");
  // S ≥ s_min = √(b² − a²) > 0 since a < b; |sin α cos α| ≤ 1/2 (docs/zone_models.md).
  const double s_min = std::sqrt((b_ - a_) * (b_ + a_));
  slope_ = a_ + a_ * a_ / (2.0 * s_min);
  curvature_ = a_ + a_ * a_ / s_min + (a_ * a_) * (a_ * a_) / (4.0 * s_min * s_min * s_min);
  // Round the bounds up a little so that they hold in exact arithmetic.
  slope_ *= 1.0 + 1e-12;
  curvature_ *= 1.0 + 1e-12;
}

double BezRange::rangeAt(double cos_alpha, double sin_alpha) const {
  const double as = a_ * sin_alpha;
  // b² − a² sin² α as (b − a|s|)(b + a|s|): no cancellation, never negative for |s| ≤ 1.
  const double abs_as = std::abs(as);
  return -a_ * cos_alpha + std::sqrt(std::max(0.0, (b_ - abs_as) * (b_ + abs_as)));
}

double BezRange::range(double relative_angle_rad) const {
  return rangeAt(std::cos(relative_angle_rad), std::sin(relative_angle_rad));
}

double BezRange::rangeDerivative(double relative_angle_rad) const {
  const double c = std::cos(relative_angle_rad), s = std::sin(relative_angle_rad);
  const double abs_as = std::abs(a_ * s);
  const double root = std::sqrt((b_ - abs_as) * (b_ + abs_as));
  return a_ * s - a_ * a_ * s * c / root;
}

}  // namespace ezlift::geometry
