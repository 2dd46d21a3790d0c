#pragma once
/// \file bez_range.h
/// The basic engagement zone (BEZ) of Von Moll et al. (J. Aerospace Information Systems 2024).

#include "ezlift/geometry/range_model.h"

namespace ezlift::geometry {

/// A range-limited pursuer (range R, capture radius r) that is faster than the aircraft
/// (speed ratio μ = v_aircraft / v_pursuer). The aircraft at p with heading ψ is engaged when
/// ‖p + μR(cos ψ, sin ψ) − c‖ ≤ R + r, i.e. with a = μR, b = R + r:
///   ρ(α) = −a cos α + √(b² − a² sin² α),
/// ρ(0) = b − a = R(1 − μ) + r (flying straight away), ρ(π) = b + a = R(1 + μ) + r (flying at the
/// centre). On each heading plane the zone is the disc of radius b centred at c − a(cos ψ, sin ψ).
/// Bounds (proofs in docs/zone_models.md, with S = √(b² − a² sin² α) ≥ √(b² − a²)):
///   |ρ'| ≤ a + a²/(2√(b² − a²)),  |ρ''| ≤ a + a²/√(b² − a²) + a⁴/(4(b² − a²)^{3/2}).
class BezRange final : public RangeModel {
 public:
  /// Preconditions: R > 0, 0 < μ < 1, r ≥ 0, all finite (LU, LU, 1). Throws
  /// std::invalid_argument otherwise.
  BezRange(double pursuer_range, double speed_ratio, double capture_radius = 0.0);

  double range(double relative_angle_rad) const override;
  double rangeAt(double cos_alpha, double sin_alpha) const override;
  double rangeDerivative(double relative_angle_rad) const override;
  double maxRange() const override { return b_ + a_; }
  double minRange() const override { return b_ - a_; }
  double slopeBound() const override { return slope_; }
  double curvatureBound() const override { return curvature_; }
  std::string name() const override { return "bez"; }
  std::vector<double> shapeParameters() const override { return {pursuer_range_, speed_ratio_, capture_radius_}; }

  /// R (LU).
  double pursuerRange() const { return pursuer_range_; }
  /// μ = v_aircraft / v_pursuer, in (0, 1).
  double speedRatio() const { return speed_ratio_; }
  /// r (LU), ≥ 0.
  double captureRadius() const { return capture_radius_; }

 private:
  double pursuer_range_, speed_ratio_, capture_radius_;
  double a_, b_;  // μR and R + r
  double slope_, curvature_;
};

}  // namespace ezlift::geometry
