#pragma once
/// \file range_model.h
/// Interface of a heading-dependent engagement-zone range.

#include <memory>
#include <string>
#include <vector>

namespace ezlift::geometry {

/// The threat range of an engagement zone as a function of the relative angle α = ψ − λ, where
/// ψ is the aircraft heading and λ the line-of-sight angle from the zone centre to the aircraft
/// (both rad). An aircraft at distance d from the centre is threatened when d ≤ ρ(α).
///
/// Requirements on implementations (relied upon by the certified checks and the mesher):
/// - ρ is 2π-periodic, even (ρ(α) = ρ(−α)), continuous, and 0 ≤ minRange() ≤ ρ ≤ maxRange();
/// - ρ is Lipschitz with slopeBound() ≥ sup |ρ'(α)| (ρ' where it exists), curvatureBound() ≥
///   sup |ρ''(α)| (+∞ allowed), and interpolationErrorBound() as documented there.
/// Implementations are immutable; all methods are thread-safe.
class RangeModel {
 public:
  virtual ~RangeModel() = default;

  /// ρ(α) in LU for a relative angle α in rad (any real value).
  virtual double range(double relative_angle_rad) const = 0;
  /// ρ(α) given cos α and sin α (a unit vector). The default calls range(atan2(sin, cos));
  /// models with a closed form in cos/sin override it to spare the trigonometry on the hot path.
  virtual double rangeAt(double cos_alpha, double sin_alpha) const;
  /// dρ/dα in LU/rad.
  virtual double rangeDerivative(double relative_angle_rad) const = 0;
  /// sup ρ (LU): the radius of the zone's conservative disc.
  virtual double maxRange() const = 0;
  /// inf ρ (LU).
  virtual double minRange() const = 0;
  /// An upper bound on |dρ/dα| (LU/rad).
  virtual double slopeBound() const = 0;
  /// An upper bound on |d²ρ/dα²| (LU/rad²); +∞ for a model with kinks (e.g. a table).
  virtual double curvatureBound() const = 0;
  /// An upper bound (LU) on |ρ(α) − Iρ(α)| where Iρ interpolates ρ linearly between the
  /// consecutive nodes α_j = j·step_rad, j ∈ ℤ (step_rad > 0). The default is min(κh²/8, σh/2)
  /// with κ = curvatureBound(), σ = slopeBound(), h = step_rad (valid for any two angles h
  /// apart); models with kinks override it (a table: ~0 when every kink is a node). The mesher
  /// charges it on every heading plane (docs/mesh_error_bound.md).
  virtual double interpolationErrorBound(double step_rad) const;
  /// Short name of the model family, e.g. "cardioid".
  virtual std::string name() const = 0;
  /// The numbers that, together with name(), determine ρ completely (e.g. {r_max, r_min} for the
  /// cardioid). Two models with equal names and equal, non-empty parameter lists have the same ρ;
  /// the mesh world uses this to share one mesh between zones. The default, an empty list, means
  /// "not known": such a model has the same shape only as itself.
  virtual std::vector<double> shapeParameters() const { return {}; }
};

/// True iff `a` and `b` are known to define the same range function: the same object, or equal
/// name() and equal non-empty shapeParameters() (compared exactly).
bool sameRangeFunction(const RangeModel& a, const RangeModel& b);

}  // namespace ezlift::geometry
