#pragma once
/// \file plan_option_names.h
/// planPath for a caller whose options have names of their own (the command line's flags, the
/// Python arguments): its input errors then name the caller's option, not the PlanOptions field.

#include <map>
#include <string>

#include "ezlift/geometry/collision_checker.h"
#include "ezlift/geometry/scenario.h"
#include "ezlift/planner/plan.h"

namespace ezlift::planner {

/// The field planPath's errors name ("PlanOptions::planner", "PlanOptions::params",
/// "PlanOptions::time_budget_s", "PlanOptions::iterations", "PlanOptions::threads", see plan.h)
/// → the caller's name for it (e.g. "--time", or "time").
using PlanOptionNames = std::map<std::string, std::string>;

/// planPath(scenario, checker, options). An InputError whose field is a key of `names` is
/// rethrown with the field names.at(field) and the same file and reason; every other error
/// (including InputErrors on other fields, e.g. the scenario's) propagates unchanged.
/// Thread-safety as planPath.
PlanResult planPathWithOptionNames(const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
                                   const PlanOptions& options, const PlanOptionNames& names);

}  // namespace ezlift::planner
