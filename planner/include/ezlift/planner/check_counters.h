#pragma once
/// \file check_counters.h
/// Counts of collision queries made on behalf of a planner.

#include <atomic>
#include <cstdint>

namespace ezlift::planner {

/// Thread-safe counters. `states`: state validity queries; `motions`: motion (edge) checks
/// between two states; `pieces`: straight/helical pieces checked inside motions.
struct CheckCounters {
  std::atomic<std::uint64_t> states{0};   ///< ZoneValidityChecker::isValid calls
  std::atomic<std::uint64_t> motions{0};  ///< DubinsMotionValidator::checkMotion calls
  std::atomic<std::uint64_t> pieces{0};   ///< CollisionChecker::checkPiece calls made by them
};

}  // namespace ezlift::planner
