#pragma once
/// \file zone_validity_checker.h
/// OMPL state validity from an ezlift collision checker.

#include <memory>

#include <ompl/base/StateValidityChecker.h>

#include "ezlift/geometry/collision_checker.h"
#include "ezlift/planner/check_counters.h"

namespace ezlift::planner {

/// A state is valid iff the checker says it is free (inside the domain, outside every zone).
/// Thread-safe when the checker is (ezlift's are).
class ZoneValidityChecker : public ompl::base::StateValidityChecker {
 public:
  /// `checker` must outlive this object; `counters` may be null.
  ZoneValidityChecker(const ompl::base::SpaceInformationPtr& si, const geometry::CollisionChecker& checker,
                      std::shared_ptr<CheckCounters> counters = nullptr);
  /// checker.checkState(toLifted(state)).free; counts the query in `counters`.
  bool isValid(const ompl::base::State* state) const override;

 private:
  const geometry::CollisionChecker& checker_;
  std::shared_ptr<CheckCounters> counters_;
};

}  // namespace ezlift::planner
