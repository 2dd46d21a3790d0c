#pragma once
/// \file table_range.h
/// A tabulated range: ρ sampled on [0, π], linear between samples (for ranges computed elsewhere,
/// e.g. for a turn-constrained pursuer).

#include <cstddef>
#include <vector>

#include "ezlift/geometry/range_model.h"

namespace ezlift::geometry {

/// ρ(α_k) = ranges[k] at α_k = πk/(K − 1), k = 0 … K − 1 (LU), linear in α between samples,
/// mirrored (ρ(−α) = ρ(α)) and 2π-periodic. ρ is Lipschitz with slopeBound() = max_k |Δρ_k|/h
/// (h = π/(K − 1)) but has kinks, so it has no curvature bound: curvatureBound() is +∞, and
/// interpolationErrorBound() uses the kinks instead: (almost) 0 when π/(K − 1) is a whole
/// multiple of the step (every kink is a node), else the slope jumps (docs/zone_models.md).
/// rangeDerivative() returns the slope of the segment to the right of α (one-sided at a kink).
class TableRange final : public RangeModel {
 public:
  /// Preconditions: 2 ≤ K ≤ kMaxTableRangeSamples, every value finite and ≥ 0, max > 0.
  /// Throws std::invalid_argument otherwise.
  explicit TableRange(std::vector<double> ranges);

  double range(double relative_angle_rad) const override;
  double rangeAt(double cos_alpha, double sin_alpha) const override;
  double rangeDerivative(double relative_angle_rad) const override;
  double maxRange() const override { return max_; }
  double minRange() const override { return min_; }
  double slopeBound() const override { return slope_; }
  double curvatureBound() const override;
  double interpolationErrorBound(double step_rad) const override;
  std::string name() const override { return "table"; }
  std::vector<double> shapeParameters() const override { return ranges_; }

  /// The samples ρ(α_k) (LU).
  const std::vector<double>& ranges() const { return ranges_; }

 private:
  /// ρ at α ∈ [0, π].
  double rangeOnHalf(double alpha) const;

  std::vector<double> ranges_;
  double step_;  // h = π/(K − 1)
  double min_, max_, slope_;
  /// Prefix sums of |slope jumps| at the 2(K − 1) kink positions m·h around the circle, twice
  /// round (for windows that wrap).
  std::vector<double> jump_prefix_;
};

/// Most samples a TableRange takes (a scenario file's `ranges` list).
inline constexpr std::size_t kMaxTableRangeSamples = 10001;

}  // namespace ezlift::geometry
