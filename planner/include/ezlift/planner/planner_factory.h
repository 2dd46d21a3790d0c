#pragma once
/// \file planner_factory.h
/// OMPL planners by name, with their parameters set the way OMPL names them. The functions are
/// thread-safe; a created planner is used like any OMPL planner (one solve at a time).

#include <string>
#include <utility>
#include <vector>

#include <ompl/base/Planner.h>

#include "ezlift/planner/planner_kind.h"

namespace ezlift::planner {

/// A parameter assignment "name=value", named as OMPL names it (e.g. range, goal_bias, rewire_factor).
using PlannerParam = std::pair<std::string, std::string>;

/// The planner names ezlift offers, in the order of the table plannerKinds() (planner_kind.h):
/// asymptotically optimal ones, rrtconnect (ezlift's DubinsRRTConnect, not OMPL's RRTConnect),
/// connect-rrtstar, hybrid-astar.
const std::vector<std::string>& plannerNames();

/// PlannerKindInfo::anytime of the planner `name` (false for an unknown name).
bool isAnytimePlanner(const std::string& name);

/// PlannerKindInfo::planar_cost_heuristic of the planner `name` (false for an unknown name): aitstar
/// and sorrtstar need planar-distance heuristics instead of Dubins lengths on this space
/// (planner_kind.h says why). ProblemSetup::makePlanner gives them the objective of
/// planner/src/planar_heuristic_path_length.h; the others get the exact forward Dubins length.
bool needsPlanarCostHeuristic(const std::string& name);

/// Creates the named planner on `si` and applies `params` (after ezlift's defaults for this
/// problem). On a RobustDubinsStateSpace, the tree planners (the RRT* family, rrtconnect,
/// connect-rrtstar) build ezlift's exact Dubins nearest-neighbour structures at setup(), on a
/// grid over that space's bounds: a planner depends on `si` alone. Throws ezlift::InputError
/// (field "--planner" or "--param") for an unknown planner, an unknown parameter, a value OMPL
/// rejects, or a setting that is unsound on the forward-only Dubins space (RRT*'s
/// delay_collision_checking=0: docs/planners.md).
ompl::base::PlannerPtr makePlanner(const std::string& name, const ompl::base::SpaceInformationPtr& si,
                                   const std::vector<PlannerParam>& params = {});

/// Throws what makePlanner(name, si, params) throws, for any problem: the planner is made on a
/// throwaway Dubins space over the unit square (no problem, no setup()) and discarded. For
/// checking a configuration before it is used, e.g. a Monte Carlo study's planner variants.
void checkPlannerParams(const std::string& name, const std::vector<PlannerParam>& params);

}  // namespace ezlift::planner
