#pragma once
/// \file cardioid_range.h
/// The cardioid range of Weintraub et al. used by Wolek et al. (2024).

#include "ezlift/geometry/range_model.h"

namespace ezlift::geometry {

/// ρ(α) = r_min + (r_max − r_min)(1 − cos α)/2. With r_min = 0 this is the paper's
/// ρ_max = R_max/2 · (1 − cos(ψ − λ)): zero when the aircraft flies straight away from the
/// centre (α = 0, the cusp) and r_max when it flies straight at it (α = π).
class CardioidRange final : public RangeModel {
 public:
  /// Precondition: 0 ≤ r_min ≤ r_max, both finite (LU). Throws std::invalid_argument otherwise.
  CardioidRange(double r_max, double r_min = 0.0);

  double range(double relative_angle_rad) const override;
  double rangeAt(double cos_alpha, double sin_alpha) const override;
  double rangeDerivative(double relative_angle_rad) const override;
  double maxRange() const override { return r_max_; }
  double minRange() const override { return r_min_; }
  double slopeBound() const override { return 0.5 * (r_max_ - r_min_); }
  double curvatureBound() const override { return 0.5 * (r_max_ - r_min_); }
  std::string name() const override { return "cardioid"; }
  std::vector<double> shapeParameters() const override { return {r_max_, r_min_}; }

  /// r_max (LU): the range when flying straight at the centre.
  double rMax() const { return r_max_; }
  /// r_min (LU): the range when flying straight away from the centre.
  double rMin() const { return r_min_; }

 private:
  double r_max_;
  double r_min_;
};

}  // namespace ezlift::geometry
