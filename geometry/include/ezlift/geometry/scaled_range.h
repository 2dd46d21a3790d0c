#pragma once
/// \file scaled_range.h
/// A range model scaled by a constant factor, and scenarios whose zone ranges are scaled.

#include <memory>
#include <string>
#include <vector>

#include "ezlift/geometry/range_model.h"
#include "ezlift/geometry/scenario.h"

namespace ezlift::geometry {

/// ρ_s(α) = s·ρ(α) for a base model ρ and a factor s > 0: the zone "s times as dangerous". Every
/// bound scales with s, so the certified checks and the mesher stay sound. Immutable, thread-safe.
class ScaledRange final : public RangeModel {
 public:
  /// Preconditions: `base` non-null, `scale` finite and > 0 (std::invalid_argument otherwise).
  ScaledRange(std::shared_ptr<const RangeModel> base, double scale);
  double range(double relative_angle_rad) const override;
  double rangeAt(double cos_alpha, double sin_alpha) const override;
  double rangeDerivative(double relative_angle_rad) const override;
  double maxRange() const override;
  double minRange() const override;
  double slopeBound() const override;
  double curvatureBound() const override;
  /// "scaled <base name>".
  std::string name() const override;
  /// The base model's parameters followed by the scale (empty if the base publishes none).
  std::vector<double> shapeParameters() const override;
  /// The unscaled model.
  const RangeModel& base() const { return *base_; }
  /// The factor s.
  double scale() const { return scale_; }

 private:
  std::shared_ptr<const RangeModel> base_;
  double scale_;
};

/// `zone` with its range scaled by `scale` (centre and range_sigma kept). scale == 1 returns the
/// zone unchanged. Preconditions as ScaledRange.
EngagementZone scaledZone(const EngagementZone& zone, double scale);

/// `scenario` with zone i's range scaled by scales[i]. Precondition: scales.size() equals the
/// number of zones (std::invalid_argument otherwise).
Scenario scaleZoneRanges(const Scenario& scenario, const std::vector<double>& scales);

/// `scenario` with every zone's range scaled by `scale`.
Scenario scaleZoneRanges(const Scenario& scenario, double scale);

}  // namespace ezlift::geometry
