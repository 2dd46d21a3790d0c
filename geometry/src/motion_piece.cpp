#include "ezlift/geometry/motion_piece.h"

#include <cmath>

namespace ezlift::geometry {

char turnLetter(Turn turn) {
  switch (turn) {
    case Turn::Left: return 'L';
    case Turn::Right: return 'R';
    case Turn::Straight: break;
  }
  return 'S';
}

double MotionPiece::curvature() const {
  switch (turn) {
    case Turn::Left: return 1.0 / turn_radius;
    case Turn::Right: return -1.0 / turn_radius;
    case Turn::Straight: break;
  }
  return 0.0;
}

LiftedState MotionPiece::stateAt(double s) const {
  const double c0 = std::cos(start.psi);
  const double s0 = std::sin(start.psi);
  if (turn == Turn::Straight) return {start.x + s * c0, start.y + s * s0, start.psi};
  const double kappa = curvature();
  const double dpsi = kappa * s;
  // x(s) = x0 + (sin(ψ0+κs) − sin ψ0)/κ, y(s) = y0 − (cos(ψ0+κs) − cos ψ0)/κ, written with
  // half-angle identities so that small κs loses no precision.
  const double half = 0.5 * dpsi;
  const double chord = (half == 0.0) ? s : 2.0 * std::sin(half) / kappa;
  const double mid = start.psi + half;
  return {start.x + chord * std::cos(mid), start.y + chord * std::sin(mid), start.psi + dpsi};
}

Eigen::Vector2d MotionPiece::turnCenter() const {
  const double sign = (turn == Turn::Left) ? 1.0 : -1.0;
  return {start.x - sign * turn_radius * std::sin(start.psi),
          start.y + sign * turn_radius * std::cos(start.psi)};
}

}  // namespace ezlift::geometry
