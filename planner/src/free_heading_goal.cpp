#include "free_heading_goal.h"

#include <cmath>

#include "ezlift/geometry/angle.h"
#include "ezlift/planner/robust_dubins_state_space.h"

namespace ezlift::planner {

FreeHeadingGoal::FreeHeadingGoal(const ompl::base::SpaceInformationPtr& si, const Eigen::Vector2d& position)
    : ompl::base::GoalSampleableRegion(si), position_(position) {
  setThreshold(1e-9);
  ompl::base::State* state = si->allocState();
  const auto valid = [&](double heading) {
    RobustDubinsStateSpace::fromLifted({position.x(), position.y(), heading}, state);
    return si->satisfiesBounds(state) && si->isValid(state);
  };
  for (unsigned int k = 0; k < kFreeHeadingGoalSamples; ++k) {
    if (valid(headingOfSample(k))) headings_.push_back(headingOfSample(k));
  }
  for (unsigned int k = 0; headings_.empty() && k < kFreeHeadingGoalScan; ++k) {
    const double heading = -geometry::kPi + 2.0 * geometry::kPi * (k + 0.5) / kFreeHeadingGoalScan;
    if (valid(heading)) headings_.push_back(heading);
  }
  if (headings_.size() > kFreeHeadingGoalSamples) headings_.resize(kFreeHeadingGoalSamples);
  si->freeState(state);
}

double FreeHeadingGoal::distanceGoal(const ompl::base::State* state) const {
  const geometry::LiftedState s = RobustDubinsStateSpace::toLifted(state);
  return std::hypot(s.x - position_.x(), s.y - position_.y());
}

double FreeHeadingGoal::headingOfSample(unsigned int k) {
  // Van der Corput (base 2) over kFreeHeadingGoalSamples = 2^6 points: bit-reversed k / 64.
  static_assert((kFreeHeadingGoalSamples & (kFreeHeadingGoalSamples - 1)) == 0, "a power of two");
  unsigned int index = k % kFreeHeadingGoalSamples, reversed = 0;
  for (unsigned int bit = kFreeHeadingGoalSamples >> 1; bit != 0; bit >>= 1, index >>= 1) {
    if (index & 1U) reversed |= bit;
  }
  return -geometry::kPi + 2.0 * geometry::kPi * static_cast<double>(reversed) / kFreeHeadingGoalSamples;
}

void FreeHeadingGoal::sampleGoal(ompl::base::State* state) const {
  const unsigned int k = next_.fetch_add(1, std::memory_order_relaxed);
  RobustDubinsStateSpace::fromLifted({position_.x(), position_.y(), headings_[k % headings_.size()]}, state);
}

unsigned int FreeHeadingGoal::maxSampleCount() const { return static_cast<unsigned int>(headings_.size()); }

}  // namespace ezlift::planner
