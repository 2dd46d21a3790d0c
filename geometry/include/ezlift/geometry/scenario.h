#pragma once
/// \file scenario.h
/// A planning scenario: domain, vehicle, boundary states and engagement zones.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "ezlift/geometry/domain.h"
#include "ezlift/geometry/engagement_zone.h"
#include "ezlift/geometry/lifted_state.h"

namespace ezlift::geometry {

/// Constant-speed Dubins vehicle.
struct Vehicle {
  double speed = 1.0;        ///< LU/TU, > 0
  double turn_radius = 0.1;  ///< LU, > 0 (maximum turn rate = speed / turn_radius)
};

/// Goal: a position and, optionally, a heading (std::nullopt = free terminal heading).
struct Goal {
  Eigen::Vector2d position{1.0, 1.0};  ///< LU
  std::optional<double> heading{0.0};  ///< rad

  /// The goal as a lifted state (heading 0 when free).
  LiftedState state() const { return {position.x(), position.y(), heading.value_or(0.0)}; }
};

/// A complete scenario. Invariants (enforced by the parser and the generator): the domain has
/// positive area, start and goal lie in the domain, zones have 0 ≤ r_min ≤ r_max and r_max > 0.
/// A plain value: copies share the (immutable) range models; concurrent reads are safe.
struct Scenario {
  Domain domain;                      ///< closed operating rectangle (LU)
  Vehicle vehicle;                    ///< speed and turn radius
  LiftedState start{0.0, 0.0, 0.0};   ///< initial state (x, y LU; ψ rad)
  Goal goal;                          ///< goal position and (optional) heading
  std::vector<EngagementZone> zones;  ///< the engagement zones; results index into this
};

}  // namespace ezlift::geometry
