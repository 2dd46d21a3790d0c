#pragma once
/// \file comparison_report.h
/// The report of `ezlift compare`: the query-level entries (one per max-error), the optional
/// plan-level section, the verdict, and the two renderings (JSON file, text table).

#include <optional>
#include <string>
#include <vector>

#include "ezlift/compare/checker_comparison.h"
#include "ezlift/compare/plan_comparison.h"

namespace ezlift::compare {

/// Plan level: the analytic checker first, then one mesh world per max-error.
struct PlanSection {
  PlanCompareOptions options;             ///< what was planned
  std::vector<PlanRunsSummary> checkers;  ///< analytic first, then one per max-error
};

/// Everything `ezlift compare` reports.
struct ComparisonReport {
  std::string scenario;  ///< file name, or "<default>"
  /// The file of the meshes compared when they are not ezlift's (givenMeshWorlds); none: ezlift's.
  std::optional<std::string> meshes;
  CompareOptions options;  ///< the query-level options
  double timer_overhead_ns = 0.0;  ///< see checker_comparison.h
  std::vector<ComparisonEntry> entries;  ///< one per max-error, in CompareOptions order
  std::optional<PlanSection> plan;       ///< when plan-level comparison was asked for

  /// Analytic-only hits over all entries (states and motions).
  std::uint64_t analyticOnlyTotal() const;
  /// Plan runs whose path failed the analytic verifier, over all checkers.
  int verificationFailures() const;
  /// True when the mesh missed nothing: analyticOnlyTotal() == 0 and no plan path failed
  /// verification (`ezlift compare` then exits 0, else 4).
  bool meshMissedNothing() const;
};

/// The report as JSON (2-space indented, trailing newline). Schema (lengths LU, angles rad, times
/// as named): docs/compare.md. Non-finite numbers become null.
/// `exit_code` is recorded as the report's "exit_code": the process exit code the caller returns
/// for it (the command line's vocabulary, not the library's).
std::string reportToJson(const ComparisonReport& report, int exit_code);

/// The report as a readable plain-text table (what `ezlift compare` prints on stdout); its last
/// line states meshMissedNothing() and `exit_code`.
std::string reportToText(const ComparisonReport& report, int exit_code);

}  // namespace ezlift::compare
