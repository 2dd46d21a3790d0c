#pragma once
// Internal to ezlift::planner: planPath with PlanOptions::threads = K > 1, a portfolio of K
// independent searches (docs/planners.md, "Threads"). Not installed.

#include "ezlift/geometry/collision_checker.h"
#include "ezlift/geometry/scenario.h"
#include "ezlift/planner/plan.h"
#include "ezlift/planner/planner_kind.h"

namespace ezlift::planner::detail {

/// K = `threads` members, each its own ProblemSetup and planner sharing `checker`, made and
/// prepared on the calling thread in member order (OMPL's seed sequence is drawn in that order),
/// solved on K threads (member 0 on this one; all joined before it returns, also when a member
/// throws: its exception is rethrown), and the cheapest member path that passes the final
/// re-check and the verifier returned (ties: the lowest member). Preconditions: the budget is
/// valid and options.planner is a portfolio planner (planPath checks both).
PlanResult planPortfolio(const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
                         const PlanOptions& options, unsigned int threads);

}  // namespace ezlift::planner::detail
