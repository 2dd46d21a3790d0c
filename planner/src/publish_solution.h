#pragma once
/// \file publish_solution.h
/// Private to ezlift::planner (not installed): how ezlift's planners hand a path they found to
/// the problem definition.

#include <memory>

#include <ompl/base/Planner.h>
#include <ompl/geometric/PathGeometric.h>

namespace ezlift::planner {

/// Reports `path` to the problem definition's intermediate-solution callback (as `planner`'s,
/// with its cost under the optimization objective, or its length without one) and adds it to the
/// problem definition as an exact solution named after `planner`. With an objective the solution
/// carries its cost, so that the problem definition ranks it against other solutions by cost
/// (OMPL compares a solution that has a cost with one that has none as equal). Precondition:
/// every edge of `path` is a forward motion checked in its flying direction.
void publishSolution(const ompl::base::Planner& planner, ompl::base::ProblemDefinition& pdef,
                     const std::shared_ptr<ompl::geometric::PathGeometric>& path);

}  // namespace ezlift::planner
