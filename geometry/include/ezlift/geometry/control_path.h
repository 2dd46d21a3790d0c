#pragma once
/// \file control_path.h
/// A planned path as a control sequence: turn left / straight / turn right, each for an arc
/// length, flown forward from a start state at the maximum turn rate.

#include <cstddef>
#include <vector>

#include "ezlift/geometry/lifted_state.h"
#include "ezlift/geometry/motion_piece.h"

namespace ezlift::geometry {

/// The most states ezlift computes along one path for a user: `sample --count` and the
/// figures' sampling (`figures`, at their finest step) are refused beyond it (bad input), so a
/// path file's numbers (e.g. a segment 1e15 LU long) cannot make the work unbounded.
inline constexpr std::size_t kMaxPathSamples = 1000000;

/// One control: `turn` held for `length` LU of arc (L and R at the maximum rate v/R).
struct ControlSegment {
  Turn turn = Turn::Straight;  ///< left, straight or right
  double length = 0.0;         ///< LU, ≥ 0
};

/// A path from `start`: the segments alone reproduce it (exact integration, piece by piece).
/// At speed v the flight time of a segment is length / v (TU). A plain value: const methods
/// are thread-safe; append() is not safe concurrently with anything else on the same object.
struct ControlPath {
  LiftedState start;          ///< where the path starts (x, y LU; ψ rad)
  double turn_radius = 0.1;   ///< LU, > 0
  std::vector<ControlSegment> segments;  ///< the controls, flown in order

  /// Total arc length (LU).
  double length() const;
  /// The segments as motion pieces, each starting where the previous one ends (ψ unwrapped).
  std::vector<MotionPiece> pieces() const;
  /// The state after arc length s (clamped to [0, length()]); ψ unwrapped.
  LiftedState stateAt(double s) const;
  /// stateAt(length()): the end state (ψ unwrapped).
  LiftedState end() const { return stateAt(length()); }
  /// States every ≤ `max_step` LU of arc, including every segment junction and both ends.
  /// Precondition: max_step > 0.
  std::vector<LiftedState> sample(double max_step) const;
  /// How many states sample(max_step) returns, saturated at SIZE_MAX (computed without
  /// sampling; max_step > 0).
  std::size_t sampleCount(double max_step) const;
  /// stateAt(s) for every s of `arc_lengths`, in O(segments + samples) when they are
  /// non-decreasing (a cursor walks the segments; an out-of-order value costs a binary search).
  /// Equal to stateAt(s) up to rounding (the arc length is measured from the segment's
  /// accumulated start instead of by repeated subtraction).
  std::vector<LiftedState> statesAt(const std::vector<double>& arc_lengths) const;
  /// Appends a segment, merging it into the last one when the turn is the same; zero-length
  /// segments are dropped.
  void append(Turn turn, double length);
  /// Appends every piece of `pieces` (their start states are ignored: integration from the
  /// current end is what defines the path).
  void append(const std::vector<MotionPiece>& pieces);
};

}  // namespace ezlift::geometry
