#pragma once
/// \file path_shortcut.h
/// Greedy shortcutting of a geometric path on a directed (forward-only) space (why:
/// docs/design_notes.md, "path_shortcut.h").

#include <cstddef>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>

namespace ezlift::planner {

/// Replaces sub-paths of `path` by direct motions: from each kept state, the farthest later
/// state whose direct motion is cheaper than the sub-path it replaces (by more than 1e-9 of its
/// cost) and is valid. Each new motion is checked with `si.checkMotion(from, to)` in flying order,
/// so a path made of checked motions stays one; states are only removed, never moved, so the
/// path's start and end are unchanged. At most O(n²) motion checks for n states.
///
/// `ptc` (optional) is evaluated before the first motion check and before every 16th after it:
/// once it holds, the pass stops and keeps the rest of the path as it is (still a path of checked
/// motions), so the pass runs at most 16 motion checks past a planner's budget. An
/// iteration-counting condition counts these evaluations like any other.
///
/// Precondition: `objective` is the problem's (motion costs are read from it; a path-length
/// objective on a RobustDubinsStateSpace gives Dubins lengths). Returns the number of states
/// removed (0 when nothing is cheaper).
std::size_t shortcutPath(const ompl::base::SpaceInformation& si, const ompl::base::OptimizationObjective& objective,
                         ompl::geometric::PathGeometric& path,
                         const ompl::base::PlannerTerminationCondition* ptc = nullptr);

}  // namespace ezlift::planner
