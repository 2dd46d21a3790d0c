#pragma once
/// \file dubins_construction.h
/// Private to ezlift::geometry: the construction shared by the fixed- and the free-heading
/// Dubins solvers (dubins_fixed_heading.cpp, dubins_free_heading.cpp): the normalised problem,
/// candidates in normalised units, their integration and acceptance, input checks and the
/// conversion to a world path.
//
// Method. The problem is normalised: translate the start to the origin and scale by 1/R so that
// R = 1. The free-heading solver also rotates the chord onto +x as in Shkel & Lumelsky (2001),
// so the start is (0, 0, α) and the goal (d, 0, β); the fixed-heading solver keeps the world
// orientation (see dubins_fixed_heading.cpp). Each word is built from the turning-circle
// centres:
//   * CSC: the straight is the common tangent of the two circles with the right orientation;
//     its heading and length come from the centre difference v (same side: v = p·e(φ);
//     opposite sides: v = p·e(φ) ∓ 2·e⊥(φ)).
//   * CCC: the middle circle touches both end circles, so its centre is at distance 2 from both;
//     both solutions are built and the shorter kept.
// Turn angles follow from tangent-point headings modulo 2π. Lengths and headings are derived
// from the same centre differences, so a rounding error in one is compensated in the other and
// the integrated end state matches the goal to rounding (to first order the tangent conditions
// hold exactly). A candidate is integrated in the normalised frame and dropped if its end
// state misses the goal; the world path is the normalised one scaled by R from the real start.
//
// Tolerances (normalised units, so relative to R):
//   kSnapAngle      a turn angle within this of 2π is a full loop and becomes 0 (e.g. a tangent
//                   heading computed 1 ulp behind the start heading must not add a loop);
//   kCoincident     circle centres closer than this are treated as the same circle;
//   kRootTolerance  negative arguments of sqrt no larger than this (times the magnitude of the
//                   terms) are rounding and clamped to 0; larger ones mean the word is infeasible;
//   kResidual       the end-state miss at which a candidate is discarded (a safety net; the
//                   construction errors are below 1e-11 in practice), plus kResidualPerUnit·d
//                   for the rounding of far goals.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/dubins.h"

namespace ezlift::geometry::detail {

using Vec2 = Eigen::Vector2d;

inline constexpr double kSnapAngle = 1e-10;
inline constexpr double kCoincident = 1e-10;
inline constexpr double kRootTolerance = 1e-12;
inline constexpr double kResidual = 1e-8;
inline constexpr double kResidualPerUnit = 1e-13;
inline constexpr double kHalfPi = 0.5 * kPi;

struct Candidate;
std::array<double, 3> worldLengths(const Candidate& c, double radius, const LiftedState& from);

inline Vec2 unit(double angle) { return {std::cos(angle), std::sin(angle)}; }
/// Rotated +90°.
inline Vec2 perp(const Vec2& v) { return {-v.y(), v.x()}; }
inline double angleOf(const Vec2& v) { return std::atan2(v.y(), v.x()); }

/// An angle mod 2π as a turn amount in [0, 2π − kSnapAngle]; near-full loops become 0.
inline double turnAmount(double angle) {
  const double a = wrapToTwoPi(angle);
  return (a > kTwoPi - kSnapAngle) ? 0.0 : a;
}

/// Square root of an argument that may be negative by rounding only; nullopt if truly negative.
/// `scale` is the magnitude of the terms the argument was computed from.
inline std::optional<double> robustSqrt(double arg, double scale) {
  if (arg >= 0.0) return std::sqrt(arg);
  if (arg >= -kRootTolerance * std::max(1.0, scale)) return 0.0;
  return std::nullopt;
}

/// Centre of the left (+1) or right (−1) turning circle of a state, normalised (R = 1).
inline Vec2 circleCentre(const Vec2& position, double psi, double side) {
  return position + side * perp(unit(psi));
}

/// The problem in the normalised frame.
struct Normalised {
  double d = 0.0;      ///< chord length / R
  double theta = 0.0;  ///< chord direction in the world (rad)
  double alpha = 0.0;  ///< start heading relative to the chord, in [0, 2π)
  double beta = 0.0;   ///< goal heading relative to the chord, in [0, 2π)
  Vec2 goal() const { return {d, 0.0}; }
};

inline Normalised normalise(const LiftedState& from, const Vec2& to, double to_psi, double radius) {
  Normalised n;
  const double dx = to.x() - from.x;
  const double dy = to.y() - from.y;
  n.d = std::hypot(dx, dy) / radius;
  if (!std::isfinite(n.d)) {
    throw std::invalid_argument("Dubins: distance / turn radius overflows");
  }
  n.theta = (dx == 0.0 && dy == 0.0) ? 0.0 : std::atan2(dy, dx);
  // Wrap the headings before subtracting θ: for a huge |ψ| (e.g. −3.1e231, found by fuzzing)
  // ψ − θ rounds to ψ and θ would be lost, while toWorld starts the path at wrapToTwoPi(ψ).
  n.alpha = wrapToTwoPi(wrapToTwoPi(from.psi) - n.theta);
  n.beta = wrapToTwoPi(wrapToTwoPi(to_psi) - n.theta);
  return n;
}

/// A candidate in normalised units: the angles / lengths of its three pieces for R = 1.
struct Candidate {
  DubinsWord word;
  std::array<double, 3> lengths;
};

inline double total(const Candidate& c) { return c.lengths[0] + c.lengths[1] + c.lengths[2]; }

inline LiftedState integrate(const LiftedState& start, DubinsWord word,
                      const std::array<double, 3>& lengths, double radius) {
  const std::array<Turn, 3> turns = turnsOf(word);
  LiftedState state = start;
  for (int i = 0; i < 3; ++i) {
    MotionPiece piece;
    piece.start = state;
    piece.turn = turns[i];
    piece.length = lengths[i];
    piece.turn_radius = radius;
    state = piece.end();
  }
  return state;
}

/// End-state miss of a normalised candidate (position, and heading unless free).
inline double residual(const Normalised& n, const Candidate& c, bool free_heading) {
  const LiftedState end = integrate({0.0, 0.0, n.alpha}, c.word, c.lengths, 1.0);
  double miss = std::hypot(end.x - n.d, end.y);
  if (!free_heading) miss = std::max(miss, std::abs(angleDifference(end.psi, n.beta)));
  return miss;
}

/// Whether a residual is small enough for the candidate to be kept.
inline bool accepted(const Normalised& n, double miss) {
  return miss <= kResidual + kResidualPerUnit * n.d;
}

// ---- assembly ----------------------------------------------------------------------------

inline DubinsPath toWorld(const LiftedState& from, const Candidate& c, double radius) {
  DubinsPath path;
  path.start = {from.x, from.y, wrapToTwoPi(from.psi)};
  path.word = c.word;
  path.turn_radius = radius;
  path.lengths = worldLengths(c, radius, from);
  return path;
}

/// Throws std::invalid_argument for a non-finite start or goal or a turn radius outside
/// [kMinDubinsTurnRadius, kMaxDubinsTurnRadius].
void checkInput(const LiftedState& from, double to_x, double to_y, double to_psi, double radius);

/// The world lengths (LU) of a normalised candidate flown from `from`. Not inlined so that the
/// products are rounded to double before anyone sums them: shortestDubinsDistance must equal
/// DubinsPath::length() bitwise even where the compiler could contract a*b + c into an FMA.
/// \throws std::invalid_argument if the path could leave the range of a double: every point of
/// the path lies within its length L of the start, so |start coordinate| + L must be finite,
/// with a margin for rounding. Distance / R can be finite while L is not (found by fuzzing: a
/// 1.9e308 LU chord with R = 2.2e296), and a start near −DBL_MAX turned an end state to −inf.
std::array<double, 3> worldLengths(const Candidate& c, double radius, const LiftedState& from);

}  // namespace ezlift::geometry::detail
