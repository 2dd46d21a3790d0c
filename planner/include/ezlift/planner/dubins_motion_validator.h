#pragma once
/// \file dubins_motion_validator.h
/// Sound OMPL motion validation: a motion is its forward Dubins path, cut into straight and
/// helical pieces, each checked whole by an ezlift collision checker — no gaps between samples.

#include <memory>

#include <ompl/base/MotionValidator.h>

#include "ezlift/geometry/collision_checker.h"
#include "ezlift/planner/check_counters.h"
#include "ezlift/planner/robust_dubins_state_space.h"

namespace ezlift::planner {

/// Checks the motion s1 → s2 in that direction only (the space is not symmetric). The end state
/// is checked as part of the last piece. Thread-safe when the checker is.
class DubinsMotionValidator : public ompl::base::MotionValidator {
 public:
  /// The space information's state space must be a RobustDubinsStateSpace; `checker` must
  /// outlive this object; `counters` may be null.
  DubinsMotionValidator(const ompl::base::SpaceInformationPtr& si, const geometry::CollisionChecker& checker,
                        std::shared_ptr<CheckCounters> counters = nullptr);

  /// True iff every piece of the shortest forward Dubins path s1 → s2 is free (a zero-length
  /// path: iff s2 is free). Asks the checker for the verdict alone (CollisionChecker::isPieceFree).
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  /// On failure, lastValid.first (if non-null) receives a state before the first hit and
  /// lastValid.second its fraction of the path length.
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& lastValid) const override;

 private:
  /// Both checkMotion()s: with `lastValid` null, only the verdict is asked for.
  bool checkPieces(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>* lastValid) const;

  const RobustDubinsStateSpace& space_;
  const geometry::CollisionChecker& checker_;
  std::shared_ptr<CheckCounters> counters_;
};

}  // namespace ezlift::planner
