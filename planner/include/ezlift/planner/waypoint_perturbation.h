#pragma once
/// \file waypoint_perturbation.h
/// Local optimisation of a path's interior states by random perturbation (why:
/// docs/design_notes.md, "waypoint_perturbation.h").

#include <cstddef>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/RandomNumbers.h>

namespace ezlift::planner {

/// `rounds` passes over the interior states of `path`. Each pass proposes, for every interior
/// state, the state moved by Gaussian steps (standard deviation `step_xy` LU in x and y, and
/// `step_xy` / `turn_radius` rad in heading), and accepts it when the two motions through it
/// become cheaper under `objective` and both pass `si.checkMotion` in flying order. When fewer
/// than a tenth of a pass's proposals are accepted the step halves. The start and end states
/// never move, so a path made of checked motions stays one and its cost never increases.
///
/// Preconditions: `step_xy` > 0 and `turn_radius` > 0 (LU; the space's Dubins turn radius); the
/// space is a RobustDubinsStateSpace. Returns the number of accepted moves. Deterministic for a
/// given state of `rng` (and, with `ptc`, for a given sequence of its answers).
/// `ptc`, when given, is evaluated once before each pass: the passes end when it is true, so
/// a planner's budget bounds them (why: docs/design_notes.md, "waypoint_perturbation.h").
std::size_t perturbWaypoints(const ompl::base::SpaceInformation& si, const ompl::base::OptimizationObjective& objective,
                             ompl::geometric::PathGeometric& path, ompl::RNG& rng, unsigned int rounds, double step_xy,
                             double turn_radius, const ompl::base::PlannerTerminationCondition* ptc = nullptr);

}  // namespace ezlift::planner
