#pragma once
/// \file path_record_check.h
/// `ezlift verify`'s check of a whole path file: the verifier (geometry/path_verifier.h) on its
/// control sequence, and every other field the file states checked against the segments and
/// the scenario, so that a file contradicting itself is never reported valid.

#include "ezlift/geometry/path_verifier.h"
#include "ezlift/geometry/scenario.h"
#include "ezlift/planner/path_io.h"

namespace ezlift::planner {

/// Verifies `record` against `scenario`: verifyPath on its start, turn radius and segments
/// (dynamics, start, goal, domain, zones), and every stated field, each problem starting with
/// the field's name:
/// - `status` must be "solved";
/// - `length` must equal the sum of the segments (within options.position_tolerance, and a
///   relative 1e-12 for long paths);
/// - `waypoints` must hold one state per junction (start and end included), each the
///   re-integrated state within options.position_tolerance (position) and
///   options.heading_tolerance (heading, modulo 2π);
/// - `goal` must be the scenario's goal: the position within options.position_tolerance, the
///   heading null exactly when the scenario's is, else within options.heading_tolerance;
/// - `turn_radius`: not below the vehicle's (verifyPath; a larger radius is a gentler, feasible
///   turn rate);
/// - `time_budget_s` and `iterations` not both, `time_budget_s` in (0, 1e6], `iterations` in
///   [1, 1e7] (the limits of `plan`), `seed` a 32-bit integer (as `plan --seed`);
/// - `first_solution_s` ≥ 0 and, for a time-bounded run, not after its last cost sample;
/// - `cost_history`: times ≥ 0 and non-decreasing, lengths ≥ 0, the last length the path's
///   (planPath ends the history with the returned path; earlier costs are the planner's own
///   measure and may differ from the re-integrated path);
/// - `checker`, when stated: "analytic" or "mesh".
/// Problems are counted and listed as in VerificationReport (the first options.max_problems).
/// Thread-safe.
geometry::VerificationReport verifyPathRecord(const PathRecord& record, const geometry::Scenario& scenario,
                                              const geometry::VerificationOptions& options = {});

}  // namespace ezlift::planner
