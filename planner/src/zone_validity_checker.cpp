#include "ezlift/planner/zone_validity_checker.h"

#include "ezlift/planner/robust_dubins_state_space.h"

namespace ezlift::planner {

ZoneValidityChecker::ZoneValidityChecker(const ompl::base::SpaceInformationPtr& si,
                                         const geometry::CollisionChecker& checker,
                                         std::shared_ptr<CheckCounters> counters)
    : ompl::base::StateValidityChecker(si), checker_(checker), counters_(std::move(counters)) {}

bool ZoneValidityChecker::isValid(const ompl::base::State* state) const {
  if (counters_) counters_->states.fetch_add(1, std::memory_order_relaxed);
  return checker_.checkState(RobustDubinsStateSpace::toLifted(state)).free;
}

}  // namespace ezlift::planner
