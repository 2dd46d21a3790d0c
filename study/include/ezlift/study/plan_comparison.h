#pragma once
/// \file plan_comparison.h
/// The plan-level comparison of `ezlift compare --plan`: plans one scenario K times with a
/// checker (seeds first_seed … first_seed + K − 1) and verifies every path with the independent
/// analytic verifier (geometry/path_verifier.h). Records: ezlift/compare/plan_comparison.h.
///
/// Every run plans in a forked child process of its own (child_process.h, runForkedJob; why:
/// docs/design_notes.md, "child_process.h"), inheriting the checker the caller built once. A run
/// whose child dies is recorded as failed with the signal, not fatal. Every run is one search
/// (PlanOptions::threads = 1) for every planner, so checks/s is one search's speed. With a time
/// budget, runs with the same seed still differ by timing; with `iterations` they are
/// reproducible. POSIX only; call from one thread (the children are forked, not exec'd).

#include <optional>

#include "ezlift/compare/plan_comparison.h"
#include "ezlift/geometry/collision_checker.h"
#include "ezlift/geometry/scenario.h"

namespace ezlift::study {

/// Throws ezlift::InputError for bad options: an unknown planner (field "--planner"), runs < 1 or
/// > 10000, time not in (0, 1e6], iterations 0.
void validatePlanCompareOptions(const compare::PlanCompareOptions& options);

/// Plans `options.runs` runs with `checker` and summarises them (`max_error` is recorded as
/// given: the mesh world's tolerance, or none). Throws ezlift::InputError for bad options
/// (validatePlanCompareOptions), endpoints inside a zone, and from the first run for whatever
/// else planPath refuses (e.g. planner parameters); std::runtime_error when a child cannot be
/// started or answers with something else than a run record.
compare::PlanRunsSummary planRuns(const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
                                  const compare::PlanCompareOptions& options,
                                  std::optional<double> max_error = std::nullopt);

}  // namespace ezlift::study
