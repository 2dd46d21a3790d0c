#include "ezlift/geometry/engagement_zone.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "ezlift/geometry/cardioid_range.h"

namespace ezlift::geometry {

EngagementZone::EngagementZone(Eigen::Vector2d center, std::shared_ptr<const RangeModel> range,
                               double range_sigma)
    : center_(std::move(center)), range_(std::move(range)), range_sigma_(range_sigma) {
  if (!range_) throw std::invalid_argument("EngagementZone: null range model");
  if (!center_.allFinite()) throw std::invalid_argument("EngagementZone: non-finite centre");
  if (!std::isfinite(range_sigma_) || range_sigma_ < 0.0) {
    throw std::invalid_argument("EngagementZone: range_sigma must be finite and >= 0");
  }
}

EngagementZone EngagementZone::cardioid(Eigen::Vector2d center, double r_max, double r_min) {
  return EngagementZone(std::move(center), std::make_shared<CardioidRange>(r_max, r_min));
}

double EngagementZone::distance(const LiftedState& state) const {
  return std::hypot(state.x - center_.x(), state.y - center_.y());
}

double EngagementZone::lineOfSightAngle(const LiftedState& state) const {
  const double dx = state.x - center_.x();
  const double dy = state.y - center_.y();
  if (dx == 0.0 && dy == 0.0) return 0.0;
  return std::atan2(dy, dx);
}

double EngagementZone::threatRange(const LiftedState& state) const {
  return range_->range(state.psi - lineOfSightAngle(state));
}

double EngagementZone::constraint(const LiftedState& state) const {
  return threatRange(state) - distance(state);
}

double EngagementZone::scaledClearance(const LiftedState& state) const {
  const double d = distance(state);
  if (d == 0.0) return 0.0;
  return d * (d - threatRange(state));
}

bool sameRangeFunction(const RangeModel& a, const RangeModel& b) {
  if (&a == &b) return true;
  const std::vector<double> pa = a.shapeParameters();
  return !pa.empty() && a.name() == b.name() && pa == b.shapeParameters();
}

double RangeModel::interpolationErrorBound(double step_rad) const {
  const double h = step_rad;
  const double lipschitz = 0.5 * slopeBound() * h;  // |f − If| ≤ 2θ(1 − θ)σh ≤ σh/2
  const double kappa = curvatureBound();
  if (!std::isfinite(kappa)) return lipschitz;
  return std::min(lipschitz, 0.125 * kappa * h * h);
}

double RangeModel::rangeAt(double cos_alpha, double sin_alpha) const {
  return range(std::atan2(sin_alpha, cos_alpha));
}

bool EngagementZone::contains(const LiftedState& state) const {
  const double dx = state.x - center_.x(), dy = state.y - center_.y();
  const double d = std::hypot(dx, dy);
  if (d > range_->maxRange()) return false;  // outside the conservative disc
  if (d == 0.0) return true;                 // the centre belongs to the closed solid
  // α = ψ − λ with (cos λ, sin λ) = (dx, dy)/d.
  const double c = std::cos(state.psi), s = std::sin(state.psi);
  return d <= range_->rangeAt((c * dx + s * dy) / d, (s * dx - c * dy) / d);
}

}  // namespace ezlift::geometry
