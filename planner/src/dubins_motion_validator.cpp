#include "ezlift/planner/dubins_motion_validator.h"

#include <stdexcept>

#include <ompl/base/SpaceInformation.h>

namespace ezlift::planner {

DubinsMotionValidator::DubinsMotionValidator(const ompl::base::SpaceInformationPtr& si,
                                             const geometry::CollisionChecker& checker,
                                             std::shared_ptr<CheckCounters> counters)
    : ompl::base::MotionValidator(si), space_(RobustDubinsStateSpace::of(si, "DubinsMotionValidator")), checker_(checker), counters_(std::move(counters)) {}

bool DubinsMotionValidator::checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const {
  // The verdict alone: the checker need not find where a hit begins (isPieceFree).
  return checkPieces(s1, s2, nullptr);
}

bool DubinsMotionValidator::checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                                        std::pair<ompl::base::State*, double>& lastValid) const {
  return checkPieces(s1, s2, &lastValid);
}

bool DubinsMotionValidator::checkPieces(const ompl::base::State* s1, const ompl::base::State* s2,
                                        std::pair<ompl::base::State*, double>* lastValid) const {
  if (counters_) counters_->motions.fetch_add(1, std::memory_order_relaxed);
  const geometry::DubinsPath path = space_.path(s1, s2);
  const std::vector<geometry::MotionPiece> pieces = path.pieces();
  double done = 0.0;
  for (const geometry::MotionPiece& piece : pieces) {
    if (counters_) counters_->pieces.fetch_add(1, std::memory_order_relaxed);
    if (lastValid == nullptr) {
      if (!checker_.isPieceFree(piece)) {
        ++invalid_;
        return false;
      }
    } else if (const geometry::CollisionResult r = checker_.checkPiece(piece); !r.free) {
      const double total = path.length();
      // Step back a little from the reported hit: the state handed back must be valid.
      const double s = std::max(0.0, done + r.arc_length - 1e-6);
      lastValid->second = total > 0.0 ? s / total : 0.0;
      if (lastValid->first != nullptr) RobustDubinsStateSpace::fromLifted(path.stateAt(s), lastValid->first);
      ++invalid_;
      return false;
    }
    done += piece.length;
  }
  // A zero-length path has no pieces: the state itself must be free.
  if (pieces.empty() && !checker_.checkState(RobustDubinsStateSpace::toLifted(s2)).free) {
    if (lastValid != nullptr) {
      lastValid->second = 0.0;
      if (lastValid->first != nullptr) space_.copyState(lastValid->first, s1);
    }
    ++invalid_;
    return false;
  }
  ++valid_;
  return true;
}

}  // namespace ezlift::planner
