#pragma once
/// \file path_verifier.h
/// The independent path verifier: re-integrates a control path and checks dynamics, domain,
/// start, goal and every engagement zone with the certified analytic check.

#include <cstddef>
#include <string>
#include <vector>

#include "ezlift/geometry/analytic_piece_check.h"
#include "ezlift/geometry/control_path.h"
#include "ezlift/geometry/scenario.h"

namespace ezlift::geometry {

/// Tolerances of verifyPath. The defaults are what `ezlift verify` and planPath use.
struct VerificationOptions {
  double position_tolerance = 1e-6;  ///< LU, start/goal position match
  double heading_tolerance = 1e-6;   ///< rad, start/goal heading match (mod 2π)
  /// LU by which re-integrated positions may overshoot the closed domain (floating-point
  /// re-integration of a path that touches the boundary, e.g. ending at a corner goal).
  double domain_tolerance = 1e-9;
  /// Certified zone checks. The tolerance is 100× below the planners' default (1e-9), so that
  /// re-integration rounding never turns a path a planner certified into a verifier failure.
  AnalyticCheckOptions check{1e-11, 5000000};
  /// Problems kept in VerificationReport::problems (all are counted in problem_count), so that a
  /// path failing everywhere does not print a line per (segment, zone) pair.
  std::size_t max_problems = 20;
};

/// The verdict. `problems` lists every failed check, one line each, first failure first.
struct VerificationReport {
  bool valid = true;                  ///< true iff every check passed
  /// One line per failed check, the first VerificationOptions::max_problems of them (empty
  /// when valid).
  std::vector<std::string> problems;
  std::size_t problem_count = 0;  ///< every failed check, listed or not
  double length = 0.0;  ///< LU
};

/// Verifies `path` against `scenario`: finite segments with length ≥ 0; turn radius not below
/// the vehicle's (|u| ≤ v/R); starts at the scenario start; ends at the goal (position, and
/// heading unless the goal heading is free); every piece inside the closed domain (exact) and
/// threatened by no zone (certified, see analytic_piece_check.h). Does not trust anything the
/// planner computed: only the start and the control sequence are read. Each piece is checked
/// against the zones near it only (the analytic checker's planar grid, queried with the piece's
/// bounding box grown by the tolerance: a zone outside it cannot threaten the piece, nor come
/// within the tolerance of it), and only up to where it leaves the domain, so the cost grows
/// with segments × nearby zones, not segments × zones. Thread-safe.
VerificationReport verifyPath(const ControlPath& path, const Scenario& scenario,
                              const VerificationOptions& options = {});

}  // namespace ezlift::geometry
