#pragma once
/// \file path_record_check.h
/// `ezlift verify`'s check of a whole path file: the verifier (geometry/path_verifier.h) on its
/// control sequence, and every other field the file states checked against the segments and
/// the scenario, so that a file contradicting itself is never reported valid.

#include "ezlift/geometry/path_verifier.h"
#include "ezlift/geometry/scenario.h"
#include "ezlift/planner/path_io.h"

namespace ezlift::planner {

/// Verifies `record` against `scenario`: verifyPath on its start, turn radius and segments, and
/// every stated field against them, each problem starting with the field's name: `status`
/// "solved"; `length` the segments' sum (within options.position_tolerance, relative 1e-12 for
/// long paths); `waypoints` one re-integrated state per junction (options.position_tolerance,
/// options.heading_tolerance modulo 2π); `goal` the scenario's (heading null exactly when the
/// scenario's is); `turn_radius` not below the vehicle's; `time_budget_s` in (0, 1e6] or
/// `iterations` in [1, 1e7], not both; `seed` 32 bits; `first_solution_s` ≥ 0 and not after the
/// last cost sample of a time-bounded run; `cost_history` times ≥ 0 non-decreasing, lengths
/// ≥ 0, the last one the path's; `checker` "analytic" or "mesh". Problems are counted and listed
/// as in VerificationReport (the first options.max_problems). Thread-safe. Why each rule:
/// docs/design_notes.md, "path_record_check.h".
geometry::VerificationReport verifyPathRecord(const PathRecord& record, const geometry::Scenario& scenario,
                                              const geometry::VerificationOptions& options = {});

}  // namespace ezlift::planner
