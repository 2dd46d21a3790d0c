#pragma once
/// \file robust_dubins_state_space.h
/// OMPL's Dubins state space with ezlift's robust Dubins solver for distance, interpolation and
/// motion-check segment counting.

#include <ompl/base/spaces/DubinsStateSpace.h>

#include "ezlift/geometry/dubins.h"
#include "ezlift/geometry/lifted_state.h"

namespace ezlift::planner {

/// Forward-only Dubins space (never isSymmetric: an aircraft is not flown backwards). States are
/// OMPL SE(2) states (x, y LU; yaw = ψ rad). distance(a, b) is the length of the shortest
/// forward Dubins path a → b (not symmetric, not a metric); interpolate(a, b, t) is the state
/// at fraction t of that path; validSegmentCount counts by that arc length. OMPL's own Dubins
/// solver is never called (why: docs/design_notes.md, "robust_dubins_state_space.h").
/// Thread-safe like OMPL's spaces (const methods allocate nothing shared).
class RobustDubinsStateSpace : public ompl::base::DubinsStateSpace {
 public:
  /// Throws std::invalid_argument unless turn_radius (LU) lies in [geometry::kMinDubinsTurnRadius,
  /// geometry::kMaxDubinsTurnRadius].
  explicit RobustDubinsStateSpace(double turn_radius);

  /// Length (LU) of the shortest forward Dubins path from → to (= flight time in TU at v = 1).
  double distance(const ompl::base::State* from, const ompl::base::State* to) const override;
  /// The state at arc length t · distance(from, to) along that path (t clamped to [0, 1]; the
  /// end points are copied exactly).
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;
  /// Segments for OMPL's discrete motion validator, counted by the Dubins arc length.
  unsigned int validSegmentCount(const ompl::base::State* from, const ompl::base::State* to) const override;

  /// R (LU).
  double turnRadius() const { return rho_; }
  /// The shortest forward Dubins path from → to (ezlift's solver).
  geometry::DubinsPath path(const ompl::base::State* from, const ompl::base::State* to) const;

  /// An SE(2) state of this space as a lifted state (x, y LU; ψ = the yaw as stored, rad).
  static geometry::LiftedState toLifted(const ompl::base::State* state);
  /// Writes a lifted state into an SE(2) state of this space, yaw wrapped to [−π, π): OMPL's
  /// SO(2) bounds (SO2StateSpace::satisfiesBounds refuses a yaw of exactly π).
  static void fromLifted(const geometry::LiftedState& lifted, ompl::base::State* state);
  /// `lifted` as fromLifted stores it: ψ wrapped into OMPL's [−π, π).
  static geometry::LiftedState asStored(const geometry::LiftedState& lifted);

  /// The state space of `si` as a RobustDubinsStateSpace; throws std::invalid_argument("USER
  /// needs a RobustDubinsStateSpace") when it is another space.
  static const RobustDubinsStateSpace& of(const ompl::base::SpaceInformationPtr& si, const char* user);
};

}  // namespace ezlift::planner
