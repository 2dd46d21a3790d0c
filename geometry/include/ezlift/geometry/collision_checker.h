#pragma once
/// \file collision_checker.h
/// The one interface every collision checker implements (analytic, mesh, or a user's own).

#include <string>

#include "ezlift/geometry/collision_result.h"
#include "ezlift/geometry/lifted_state.h"
#include "ezlift/geometry/motion_piece.h"

namespace ezlift::geometry {

/// "Is this state / this piece of motion free?" in the lifted frame (x, y LU; ψ rad, any
/// value: heading is periodic). Implementations are *sound*: a piece reported free never
/// enters an obstacle nor leaves the domain. Implementations must make both queries const and
/// safe to call concurrently from several threads.
class CollisionChecker {
 public:
  virtual ~CollisionChecker() = default;
  /// Free = finite, inside the closed domain and in no obstacle.
  virtual CollisionResult checkState(const LiftedState& state) const = 0;
  /// Free = every point of the piece is free. Non-finite or negative-length pieces are not free.
  virtual CollisionResult checkPiece(const MotionPiece& piece) const = 0;
  /// checkPiece(piece).free, for callers that need no more than the verdict: a checker may
  /// answer it sooner (it need not find where a hit begins, nor which zone is hit first).
  virtual bool isPieceFree(const MotionPiece& piece) const { return checkPiece(piece).free; }
  /// Short name for reports, e.g. "analytic" or "mesh".
  virtual std::string name() const = 0;
};

}  // namespace ezlift::geometry
