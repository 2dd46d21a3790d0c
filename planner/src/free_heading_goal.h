#pragma once
/// \file free_heading_goal.h
/// The goal of a scenario whose goal heading is free (null): the goal position, any heading.
/// Internal to the planner library.

#include <atomic>
#include <vector>

#include <Eigen/Core>
#include <ompl/base/goals/GoalSampleableRegion.h>

namespace ezlift::planner {

/// Satisfied at the exact goal position (threshold 1e-9 LU) whatever the heading. It hands out a
/// *finite* set of goal states, all of them valid for the space information's validity checker:
/// the valid ones of kFreeHeadingGoalSamples headings in van der Corput order (each prefix of the
/// sequence spreads over the circle), or, when none of those is valid (a zone leaves only a
/// narrow band of headings free), the first kFreeHeadingGoalSamples valid ones of
/// kFreeHeadingGoalScan evenly spaced headings. Deterministic, no random numbers.
/// maxSampleCount() is their number:
/// OMPL's planners (the informed samplers' constructors, FMT*'s assureGoalIsSampled, BIT*'s and
/// AIT*'s goal vertices) loop until they have drawn maxSampleCount() goal states, so an
/// unbounded count would make them ignore every budget; and OMPL's PlannerInputStates::nextGoal()
/// stops at the first invalid sample, after which FMT* dereferences a goal it never set.
/// Precondition: `si` is set up (its validity checker is used in the constructor).
/// Thread-safe: sampleGoal may be called concurrently (PRM* samples from two threads).
class FreeHeadingGoal : public ompl::base::GoalSampleableRegion {
 public:
  FreeHeadingGoal(const ompl::base::SpaceInformationPtr& si, const Eigen::Vector2d& position);

  double distanceGoal(const ompl::base::State* state) const override;
  /// The next valid heading (after maxSampleCount() draws it starts over).
  /// Precondition: maxSampleCount() > 0 (canSample()).
  void sampleGoal(ompl::base::State* state) const override;
  /// The number of valid goal headings found (0: none, and no planner can reach the goal).
  unsigned int maxSampleCount() const override;

  /// The valid goal headings handed out, in order (rad, in [−π, π)).
  const std::vector<double>& headings() const { return headings_; }

  /// The k-th heading of the van der Corput sequence over kFreeHeadingGoalSamples (rad, [−π, π)).
  static double headingOfSample(unsigned int k);

 private:
  Eigen::Vector2d position_;
  std::vector<double> headings_;
  mutable std::atomic<unsigned int> next_{0};
};

/// Number of distinct goal states a free-heading goal hands out at most: 2π/64 ≈ 0.1 rad apart.
inline constexpr unsigned int kFreeHeadingGoalSamples = 64;
/// Headings scanned (2π/4096 ≈ 1.5 mrad apart) when none of the kFreeHeadingGoalSamples is valid.
inline constexpr unsigned int kFreeHeadingGoalScan = 4096;

}  // namespace ezlift::planner
