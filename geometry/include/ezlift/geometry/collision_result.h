#pragma once
/// \file collision_result.h
/// The answer of a collision query on a state or a motion piece, shared by every checker.

namespace ezlift::geometry {

/// What a query found. `free` is the only field a planner needs; the rest says why not.
struct CollisionResult {
  enum class Reason { kNone, kZone, kDomain, kInvalidInput };
  bool free = true;
  Reason reason = Reason::kNone;
  /// Index of the first zone hit along the query (in scenario order of the checker's zones),
  /// −1 when none.
  int zone = -1;
  /// Arc length (LU) along the piece where the hit was detected (0 for state queries). For the
  /// certified analytic check this is a point at or before which the piece is still free up to
  /// the check's tolerance; it is not a precise contact point.
  double arc_length = 0.0;

  static CollisionResult clear() { return {}; }
  static CollisionResult zoneHit(int zone_index, double s) {
    return {false, Reason::kZone, zone_index, s};
  }
  static CollisionResult domainExit(double s) { return {false, Reason::kDomain, -1, s}; }
  static CollisionResult invalidInput() { return {false, Reason::kInvalidInput, -1, 0.0}; }
};

}  // namespace ezlift::geometry
