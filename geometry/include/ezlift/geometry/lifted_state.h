#pragma once
/// \file lifted_state.h
/// A state of the Dubins aircraft in the lifted space (x, y, ψ).

#include <Eigen/Core>

namespace ezlift::geometry {

/// Aircraft state in the lifted frame: position (x, y) in length units (LU) and heading ψ in
/// radians measured counter-clockwise from the +x axis. ψ is not required to be wrapped; every
/// consumer treats it modulo 2π unless documented otherwise. A plain value (thread-safe reads).
struct LiftedState {
  double x = 0.0;    ///< LU
  double y = 0.0;    ///< LU
  double psi = 0.0;  ///< rad

  /// (x, y) (LU).
  Eigen::Vector2d position() const { return {x, y}; }
  /// Unit vector of the heading direction (cos ψ, sin ψ).
  Eigen::Vector2d headingVector() const;
};

/// True when all three components are finite.
bool isFinite(const LiftedState& state);

}  // namespace ezlift::geometry
