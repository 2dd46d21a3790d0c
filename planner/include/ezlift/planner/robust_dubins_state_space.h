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
/// at fraction t of that path; validSegmentCount counts by that arc length (OMPL 1.5.2 counts by
/// the SE(2) distance). OMPL's own solver, which aborts on internal assertions for some pairs,
/// is never called. Thread-safe like OMPL's spaces (const methods allocate nothing shared).
class RobustDubinsStateSpace : public ompl::base::DubinsStateSpace {
 public:
  /// Precondition: turn_radius > 0 (LU).
  explicit RobustDubinsStateSpace(double turn_radius);

  double distance(const ompl::base::State* from, const ompl::base::State* to) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;
  unsigned int validSegmentCount(const ompl::base::State* from, const ompl::base::State* to) const override;

  double turnRadius() const { return rho_; }
  /// The shortest forward Dubins path from → to (ezlift's solver).
  geometry::DubinsPath path(const ompl::base::State* from, const ompl::base::State* to) const;

  static geometry::LiftedState toLifted(const ompl::base::State* state);
  static void fromLifted(const geometry::LiftedState& lifted, ompl::base::State* state);
};

}  // namespace ezlift::planner
