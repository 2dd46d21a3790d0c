#pragma once
/// \file scenario_generator.h
/// Random scenarios following the Monte Carlo protocol of Wolek et al. (2024), Section 4.
///
/// Protocol: of the N zones, ceil(N/2) are uniform in the domain and floor(N/2) Gaussian
/// (isotropic, at the domain centre, σ = gaussian_sigma · width LU, redrawn until inside the
/// closed domain); uniform zones first. Each zone is a cardioid (r_max, r_min) or uses `range`.
/// Domain, vehicle, start and goal are copied from the options (defaults: the paper's). With
/// reject_start_goal_inside a placement threatening the start or the goal is redrawn (for a
/// free goal heading: one whose conservative disc covers the goal position), at most
/// kMaxPlacementAttempts draws per zone. Details: docs/design_notes.md, "scenario_generator.h".
///
/// ## Determinism
/// The output depends only on the options: bit-for-bit identical across machines, compilers and
/// standard libraries (SplitMix64 and an fma-only Box–Muller, no libm; how:
/// docs/design_notes.md, "scenario_generator.h"). Requires IEEE-754 doubles evaluated in double
/// precision (FLT_EVAL_METHOD == 0; checked at compile time) and no -ffast-math. Caveat: the
/// rejection test uses libm (EngagementZone::contains), so a draw within rounding of a start or
/// goal zone's boundary (probability ~1e-16) may be accepted on one platform and redrawn on
/// another. Draw order: zone by zone; a uniform zone takes two uniforms (x then y) per attempt,
/// a Gaussian zone one accepted polar pair (z_x, z_y).

#include <cstdint>
#include <memory>

#include "ezlift/geometry/domain.h"
#include "ezlift/geometry/lifted_state.h"
#include "ezlift/geometry/range_model.h"
#include "ezlift/geometry/scenario.h"

namespace ezlift::geometry {

/// Options of generateScenario (see the protocol above). Defaults: the paper's set-up with N = 16.
struct GeneratorOptions {
  int zones = 16;              ///< N, 0 <= N <= kMaxScenarioZones
  std::uint64_t seed = 1;      ///< any value
  double r_max = 0.15;         ///< LU, finite, > 0 (as in the parser, r_max = 0 is rejected)
  double r_min = 0.0;          ///< LU, 0 <= r_min <= r_max
  /// When set, every zone uses this model (shared) and r_max/r_min are ignored; its
  /// maxRange() must be finite and > 0. The CLI's `--model bez` builds a BezRange here.
  std::shared_ptr<const RangeModel> range;
  double gaussian_sigma = 0.2; ///< standard deviation in units of the domain width, finite, >= 0
  Domain domain;               ///< validated like a scenario's domain
  Vehicle vehicle;             ///< validated like a scenario's vehicle
  LiftedState start{0, 0, 0};  ///< finite, in the domain
  Goal goal;                   ///< finite, in the domain; heading may be free
  /// Redraw a zone whose solid threatens the start or the goal (see the protocol above).
  bool reject_start_goal_inside = true;
};

/// Draws attempted per zone before giving up.
inline constexpr int kMaxPlacementAttempts = 100000;

/// Generates a scenario (see the protocol above). Throws ezlift::InputError with file
/// "<argument>" and the option name as field ("zones", "r_max", "r_min", "gaussian_sigma",
/// "domain.x", "vehicle.speed", "start", "goal", ...) on invalid options or when a zone cannot
/// be placed.
/// Pure and thread-safe (no global random state).
Scenario generateScenario(const GeneratorOptions& options);

}  // namespace ezlift::geometry
