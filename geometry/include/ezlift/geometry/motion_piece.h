#pragma once
/// \file motion_piece.h
/// One piece of Dubins motion: a straight line on a heading plane or a helix in the lifted space.

#include <Eigen/Core>

#include "ezlift/geometry/lifted_state.h"

namespace ezlift::geometry {

/// Control of a piece: turn left (ψ' = +v/R), fly straight, or turn right (ψ' = −v/R).
enum class Turn { Left, Straight, Right };

/// 'L', 'S' or 'R'.
char turnLetter(Turn turn);

/// A piece of forward Dubins motion from `start` over arc length `length` (LU, ≥ 0).
/// In the lifted space a straight piece is a segment on the heading plane ψ = start.psi and a
/// turn is a helix of radius `turn_radius` (LU) and pitch 2π (ψ changes by 1/R rad per LU).
/// At speed v the piece takes length / v TU. A plain value; all methods are pure and thread-safe.
struct MotionPiece {
  LiftedState start;           ///< state at arc length 0 (x, y LU; ψ rad)
  Turn turn = Turn::Straight;  ///< the control held over the piece
  double length = 0.0;       ///< LU, ≥ 0
  double turn_radius = 1.0;  ///< LU, > 0; unused for straight pieces

  /// Signed curvature κ (1/LU): +1/R left, 0 straight, −1/R right.
  double curvature() const;
  /// The state after arc length s ∈ [0, length] (exact integration). The returned ψ is
  /// start.psi + κ s, *not* wrapped, so a helix stays continuous across the seam.
  LiftedState stateAt(double s) const;
  /// stateAt(length).
  LiftedState end() const { return stateAt(length); }
  /// Centre (LU) of the turning circle; precondition: turn != Straight.
  Eigen::Vector2d turnCenter() const;
};

}  // namespace ezlift::geometry
