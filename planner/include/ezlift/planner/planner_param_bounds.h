#pragma once
/// \file planner_param_bounds.h
/// The range ezlift accepts for every numeric planner parameter (OMPL only suggests ranges; why:
/// docs/planners.md). makePlanner refuses a value outside these ranges, and a numeric parameter
/// that has no entry here at all.

#include <optional>
#include <string>

namespace ezlift::planner {

/// The accepted values of one numeric parameter: lo ≤ v ≤ hi (lo < v when lo_open), integers
/// only when `integer`. Lengths are in LU; the rest are counts or dimensionless factors.
struct PlannerParamBound {
  double lo = 0.0;        ///< smallest value (excluded when lo_open)
  double hi = 0.0;        ///< largest value (DBL_MAX: no upper limit but finiteness)
  bool lo_open = false;   ///< lo itself is refused
  bool integer = false;   ///< whole numbers only, written as digits
  const char* unit = "";  ///< e.g. "LU", "" for a count or factor (for messages)
};

/// The bound of a parameter, by its name without the prefix of a composed planner
/// (connect-rrtstar's "connect.range" and "astar.step" are looked up as "range" and "step").
/// Empty for a name that has none (booleans have none: they take 0, 1, true or false).
std::optional<PlannerParamBound> plannerParamBound(const std::string& name);

/// The value as the parameter's bound accepts it; throws ezlift::InputError (field "--param",
/// "name=value: must be ...") otherwise. Precondition: plannerParamBound(name) is set.
double checkPlannerParamValue(const std::string& name, const std::string& value);

}  // namespace ezlift::planner
