#pragma once
/// \file angle.h
/// Angle conventions of ezlift. All angles are in radians. Headings ψ live on SO(2): the lifted
/// space (x, y, ψ) is periodic in ψ with period 2π. This header is the one place angles are
/// wrapped.

namespace ezlift::geometry {

/// π (rad), to double precision.
inline constexpr double kPi = 3.14159265358979323846;
/// 2π (rad): the period of the heading ψ.
inline constexpr double kTwoPi = 2.0 * kPi;

/// Wraps `angle_rad` into [0, 2π). Non-finite input is returned unchanged.
double wrapToTwoPi(double angle_rad);

/// Wraps `angle_rad` into (−π, π]. Non-finite input is returned unchanged.
double wrapToPi(double angle_rad);

/// Signed smallest difference `to − from` in (−π, π] (rad).
///
/// All three functions are pure and thread-safe.
double angleDifference(double from_rad, double to_rad);

}  // namespace ezlift::geometry
