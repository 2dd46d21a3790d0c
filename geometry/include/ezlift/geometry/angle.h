#pragma once
/// \file angle.h
/// Angle conventions of ezlift. All angles are in radians. Headings ψ live on SO(2): the lifted
/// space (x, y, ψ) is periodic in ψ with period 2π. This header is the one place angles are
/// wrapped.

#include <cmath>

namespace ezlift::geometry {

namespace detail {
/// The out-of-line part of wrapToTwoPi() (fmod-based), for angles outside (−2π, 4π).
double wrapToTwoPiSlow(double angle_rad);
}  // namespace detail

/// π (rad), to double precision.
inline constexpr double kPi = 3.14159265358979323846;
/// 2π (rad): the period of the heading ψ.
inline constexpr double kTwoPi = 2.0 * kPi;

/// Wraps `angle_rad` into [0, 2π). Non-finite input is returned unchanged. The result equals
/// `fmod`-based wrapping bitwise; angles in (−2π, 4π) take an inline path without `fmod`
/// (there the reduction is exact: Sterbenz).
inline double wrapToTwoPi(double angle_rad) {
  if (angle_rad >= 0.0) {
    if (angle_rad < kTwoPi) return angle_rad;
    if (angle_rad < 2.0 * kTwoPi) return angle_rad - kTwoPi;
  } else if (angle_rad > -kTwoPi) {
    const double a = angle_rad + kTwoPi;
    return a >= kTwoPi ? 0.0 : a;  // a tiny negative angle plus 2π can round to 2π
  }
  return detail::wrapToTwoPiSlow(angle_rad);
}

/// Wraps `angle_rad` into (−π, π]. Non-finite input is returned unchanged.
double wrapToPi(double angle_rad);

/// Signed smallest difference `to − from` in (−π, π] (rad).
double angleDifference(double from_rad, double to_rad);

/// `angle_rad` minus the nearest multiple of 2π: in [−π, π] up to rounding (not bitwise
/// wrapToPi; exactly wrapToPi for |angle| ≥ 1e3 and NaN). For small angle differences on hot
/// paths, where `fmod` costs more than the rest of the computation.
inline double wrapToPiFast(double angle_rad) {
  if (!(std::abs(angle_rad) < 1e3)) return wrapToPi(angle_rad);
  constexpr double kInvTwoPi = 1.0 / kTwoPi;
  constexpr long kOffset = 1000;  // keeps the truncated value positive, so it is a floor
  const long turns = static_cast<long>(angle_rad * kInvTwoPi + (0.5 + kOffset)) - kOffset;
  return angle_rad - static_cast<double>(turns) * kTwoPi;
}

/// |angleDifference(from, to)| up to rounding, without `fmod` for differences below 1e9 rad
/// (it measures a miss; not bitwise equal to the exact one).
inline double absAngleDifferenceFast(double from_rad, double to_rad) {
  constexpr double kInvTwoPi = 1.0 / kTwoPi;
  const double d = std::abs(to_rad - from_rad);
  if (!(d < 1e9)) return std::abs(angleDifference(from_rad, to_rad));
  const double turns = static_cast<double>(static_cast<long>(d * kInvTwoPi + 0.5));
  return std::abs(d - turns * kTwoPi);
}

// Every function here is pure and thread-safe.

}  // namespace ezlift::geometry
