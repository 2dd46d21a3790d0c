#pragma once
/// \file planned_path.h
/// A path as a planner found it: the Dubins pieces of its edges, each from the exact state where
/// its edge starts, and the same motion as one control sequence.

#include <vector>

#include "ezlift/geometry/control_path.h"
#include "ezlift/geometry/motion_piece.h"

namespace ezlift::planner {

/// `pieces` are what the planner's motion validator checked: the shortest Dubins path of each
/// edge (start → goal order), every piece starting at its edge's exact start state (or where the
/// previous piece of the same edge ends), plus the exact connection to the goal that planPath
/// adds. `controls` is the same motion flown from the scenario's start as one control sequence
/// (consecutive pieces with the same turn merged): what path files hold and the verifier
/// re-integrates. The two differ only by rounding (the junctions of re-integrated pieces drift
/// from the planner's states by a few ulps), which the verifier's tolerances absorb. A plain value.
struct PlannedPath {
  geometry::ControlPath controls;            ///< the motion as one control sequence from the start
  std::vector<geometry::MotionPiece> pieces;  ///< the pieces as the planner validated them
};

}  // namespace ezlift::planner
