#include "ezlift/geometry/cardioid_range.h"

#include <cmath>
#include <stdexcept>

namespace ezlift::geometry {

CardioidRange::CardioidRange(double r_max, double r_min) : r_max_(r_max), r_min_(r_min) {
  if (!std::isfinite(r_max) || !std::isfinite(r_min) || r_min < 0.0 || r_min > r_max) {
    throw std::invalid_argument("CardioidRange: need finite 0 <= r_min <= r_max");
  }
}

double CardioidRange::range(double relative_angle_rad) const {
  return r_min_ + 0.5 * (r_max_ - r_min_) * (1.0 - std::cos(relative_angle_rad));
}

double CardioidRange::rangeAt(double cos_alpha, double /*sin_alpha*/) const {
  return r_min_ + 0.5 * (r_max_ - r_min_) * (1.0 - cos_alpha);
}

double CardioidRange::rangeDerivative(double relative_angle_rad) const {
  return 0.5 * (r_max_ - r_min_) * std::sin(relative_angle_rad);
}

}  // namespace ezlift::geometry
