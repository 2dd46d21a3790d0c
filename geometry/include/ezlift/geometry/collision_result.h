#pragma once
/// \file collision_result.h
/// The answer of a collision query on a state or a motion piece, shared by every checker.

namespace ezlift::geometry {

/// What a query found. `free` is the only field a planner needs; the rest says why not.
struct CollisionResult {
  /// Why a query is not free.
  enum class Reason {
    kNone,         ///< free
    kZone,         ///< inside / through an obstacle (`zone` says which)
    kDomain,       ///< outside / leaving the domain
    kInvalidInput  ///< non-finite state, negative length or bad turn radius
  };
  /// True iff the state / the whole piece is free.
  bool free = true;
  /// kNone when free.
  Reason reason = Reason::kNone;
  /// Index of the first zone hit along the query (in scenario order of the checker's zones),
  /// −1 when none.
  int zone = -1;
  /// Arc length (LU) along the piece where the hit was detected (0 for state queries). For the
  /// certified analytic check this is a point at or before which the piece is still free up to
  /// the check's tolerance; it is not a precise contact point.
  double arc_length = 0.0;

  /// A free result.
  static CollisionResult clear() { return {}; }
  /// A hit of zone `zone_index` detected at arc length `s` (LU).
  static CollisionResult zoneHit(int zone_index, double s) {
    return {false, Reason::kZone, zone_index, s};
  }
  /// Leaving the domain at arc length `s` (LU).
  static CollisionResult domainExit(double s) { return {false, Reason::kDomain, -1, s}; }
  /// A query that could not be answered (not free).
  static CollisionResult invalidInput() { return {false, Reason::kInvalidInput, -1, 0.0}; }
};

}  // namespace ezlift::geometry
