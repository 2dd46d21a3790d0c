#pragma once
/// \file engagement_zone.h
/// A dynamic engagement zone (EZ): a centre plus a heading-dependent range model.

#include <memory>

#include <Eigen/Core>

#include "ezlift/geometry/lifted_state.h"
#include "ezlift/geometry/range_model.h"

namespace ezlift::geometry {

/// An engagement zone centred at (x_i, y_i) (LU). In the lifted space it is the static closed
/// solid O_i = {(x, y, ψ) : d ≤ ρ(ψ − λ)} (a "twisted cardioid" for the cardioid model), where d
/// is the distance from the centre and λ the line-of-sight angle from the centre to (x, y).
/// The centre itself (d = 0, λ undefined) always belongs to the solid.
/// Immutable and thread-safe; copies share the range model.
class EngagementZone {
 public:
  /// Precondition: `center` finite, `range` non-null, `range_sigma` finite and ≥ 0. Throws
  /// std::invalid_argument otherwise.
  EngagementZone(Eigen::Vector2d center, std::shared_ptr<const RangeModel> range,
                 double range_sigma = 0.0);

  /// Convenience: a cardioid zone (see CardioidRange).
  static EngagementZone cardioid(Eigen::Vector2d center, double r_max, double r_min = 0.0);

  /// The centre (x_i, y_i) (LU).
  const Eigen::Vector2d& center() const { return center_; }
  /// The heading-dependent range ρ.
  const RangeModel& range() const { return *range_; }
  /// The range model, shared (never null).
  const std::shared_ptr<const RangeModel>& rangePtr() const { return range_; }
  /// σ ≥ 0 of the zone's uncertain range: the true range is s·ρ with s ~ Normal(1, σ²)
  /// (see path_risk.h). 0 (the default) means the range is known: a hard constraint.
  double rangeSigma() const { return range_sigma_; }
  /// Radius (LU) of the conservative disc, the projection of the solid on the plane.
  double maxRange() const { return range_->maxRange(); }

  /// Distance d (LU) from the centre to the state's position.
  double distance(const LiftedState& state) const;
  /// Line-of-sight angle λ (rad, in (−π, π]) from the centre to the state's position; 0 at the
  /// centre.
  double lineOfSightAngle(const LiftedState& state) const;
  /// ρ(ψ − λ) (LU) at the state.
  double threatRange(const LiftedState& state) const;
  /// The paper's constraint g = ρ(ψ − λ) − d (LU): the state is threatened iff g ≥ 0.
  double constraint(const LiftedState& state) const;
  /// G = d² − d·ρ(ψ − λ) (LU²): same sign as −g where d > 0, zero at the centre. Unlike g, G is
  /// Lipschitz everywhere, including at the cusp (see analytic_piece_check.h for the bounds).
  /// The state is threatened iff G ≤ 0.
  double scaledClearance(const LiftedState& state) const;
  /// True iff the state lies in the closed solid (d ≤ ρ).
  bool contains(const LiftedState& state) const;

 private:
  Eigen::Vector2d center_;
  std::shared_ptr<const RangeModel> range_;
  double range_sigma_ = 0.0;
};

}  // namespace ezlift::geometry
