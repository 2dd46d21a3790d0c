#pragma once
/// \file plan_comparison.h
/// Plan level: does the choice of collision checker change the plan? The records of that
/// comparison (its options, each run, the summary per checker), as `ezlift compare --plan`
/// reports them (comparison_report.h). ezlift::study runs it (ezlift/study/plan_comparison.h):
/// K runs per checker, seeds first_seed … first_seed + K − 1, every path verified with the
/// independent analytic verifier (geometry/path_verifier.h).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ezlift::compare {

/// What study::planRuns plans, how long and how often.
struct PlanCompareOptions {
  std::string planner = "rrtstar";         ///< one of planner::plannerNames()
  double time_s = 1.0;                     ///< per run (s), ignored with `iterations`
  std::optional<std::uint64_t> iterations;  ///< bound by planner iterations instead
  int runs = 3;                            ///< K ≥ 1
  std::uint32_t first_seed = 1;            ///< run k uses seed first_seed + k
};

/// One planning run.
struct PlanRun {
  std::uint32_t seed = 0;                   ///< OMPL seed of the run
  bool solved = false;                      ///< planPath's verdict
  double length = 0.0;                      ///< LU (when solved)
  std::optional<double> first_solution_s;   ///< s until the first solution, if any
  double planning_s = 0.0;                  ///< s of wall-clock time in the planner
  std::uint64_t state_checks = 0;           ///< state validity queries
  std::uint64_t motion_checks = 0;          ///< motion checks
  std::uint64_t piece_checks = 0;           ///< piece queries inside motion checks
  /// (state_checks + piece_checks) / planning_s: collision queries answered per second.
  double checks_per_s = 0.0;
  /// Whether a path came back (solved, or a candidate rejected by planPath's own checks) and, if
  /// so, whether verifyPath accepts it.
  bool has_path = false;
  bool verified = false;  ///< verifyPath accepted the path (false without one)
  std::string message;  ///< why not solved / what failed (empty when solved and verified)
};

/// Aggregate over the runs of one checker.
struct PlanRunsSummary {
  std::string checker;         ///< the checker's name()
  std::optional<double> max_error;  ///< mesh checkers: the world's max_error
  std::vector<PlanRun> runs;   ///< in seed order
  int solved = 0;              ///< runs that solved
  /// Paths that came back but fail verifyPath: with a sound checker, 0.
  int verification_failures = 0;
  std::optional<double> median_length;            ///< over solved runs
  std::optional<double> median_first_solution_s;  ///< over runs that found one
  double median_checks_per_s = 0.0;  ///< over all runs
};

}  // namespace ezlift::compare
