#pragma once
/// \file risk_sweep.h
/// The length-versus-risk trade-off sweep (`ezlift risk`): plan at each level of caution (a range
/// scale or a bound on the engagement probability, risk_level.h), K runs per level, keep the
/// shortest verified path, and write the Pareto front. Definitions in docs/risk.md.
///
/// Directory layout (DIR = RiskSweepOptions::out_dir):
///   DIR/sweep.json      the sweep's protocol (a resumed sweep must match it)
///   DIR/scenario.json   the nominal scenario every run plans on
///   DIR/runs/level_I_run_K.json   each run's path file (written by `ezlift plan --output`)
///   DIR/levels.jsonl    one line per finished level (append-only, fdatasync'ed)
///   DIR/level_I.json    the level's kept path (the shortest verified run), when solved
///   DIR/pareto.json, DIR/pareto.csv   the summary, written atomically at the end
///   DIR/lock            held while the sweep runs: a second sweep on DIR is refused
/// Resumable: killed at any moment (SIGKILL included), a rerun with the same options keeps every
/// finished level and every finished run and does the rest.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ezlift/geometry/checker_kind.h"
#include "ezlift/geometry/scenario.h"
#include "ezlift/planner/planner_kind.h"

namespace ezlift::study {

/// What the levels are.
enum class RiskSweepKind {
  kScales,    ///< range scales S > 0 (plan --range-scale)
  kMaxRisks,  ///< engagement probability bounds in (0, 1) (plan --max-risk)
};

/// "scales" or "max_risks".
std::string riskSweepKindName(RiskSweepKind kind);

/// A sweep.
struct RiskSweepOptions {
  geometry::Scenario scenario;          ///< the nominal scenario
  std::string scenario_source = "<default>";  ///< named in messages
  RiskSweepKind kind = RiskSweepKind::kScales;  ///< what the levels are
  std::vector<double> levels;           ///< 1 to 1000 distinct levels
  std::string planner = planner::plannerKindName(planner::kDefaultPlannerKind);  ///< planner_kind.h
  std::string checker = geometry::checkerKindName(geometry::kDefaultCheckerKind);  ///< checker_kind.h
  double mesh_max_error = 1e-3;         ///< LU, for the mesh checker
  double time_s = 1.0;                  ///< budget per run (s)
  int runs = 1;                         ///< K runs per level, seeds seed, seed + 1, …; 1 ≤ K ≤ 1000
  int jobs = 1;                         ///< runs at once, 1 ≤ J ≤ 256
  std::uint32_t seed = 1;               ///< the first run's OMPL seed (run k: seed + k)
  std::string out_dir;                  ///< DIR
  /// The `ezlift` executable that runs each plan in a process of its own (`ezlift plan`, through
  /// runChildProcess of child_process.h: a fresh process per run reproduces OMPL's seeding).
  /// Empty: this process's own executable.
  std::string ezlift_executable;
};

/// One level's outcome.
struct RiskLevelOutcome {
  std::size_t index = 0;                ///< into RiskSweepOptions::levels
  double level = 0.0;                   ///< the scale or the probability bound
  bool solved = false;                  ///< some run gave a verified path (meeting the bound)
  int runs_solved = 0;                  ///< how many runs did
  double length = 0.0;                  ///< LU, of the kept path
  double margin = 0.0;                  ///< its certified margin (+∞ possible)
  std::optional<double> engagement_probability;  ///< when some zone has range_sigma > 0
  std::string path_file;                ///< "level_I.json" when solved
  double seconds = 0.0;                 ///< wall time from its first run's start to its last run's end
};

/// The sweep's results.
struct RiskSweepResult {
  std::vector<RiskLevelOutcome> levels;  ///< in the order of RiskSweepOptions::levels
  std::vector<std::size_t> pareto_front;  ///< indices of the non-dominated solved levels
  /// Pairs (looser level, stricter level) where the stricter level's path is shorter: the
  /// looser one's search fell short of its optimum (reported, never hidden or "fixed").
  std::vector<std::pair<std::size_t, std::size_t>> non_monotone;
  std::size_t resumed_levels = 0;        ///< levels found finished in DIR
};

/// Validates the options (InputError naming the CLI's flags: --scales / --max-risks, --runs,
/// --jobs, --time, --out, --checker, --planner), then runs or resumes the sweep. `progress`
/// (optional) gets one line per finished run and level. Throws InputError when DIR holds a sweep
/// with another protocol or scenario, or another sweep holds its lock.
RiskSweepResult runRiskSweep(const RiskSweepOptions& options,
                             const std::function<void(const std::string&)>& progress = {});

/// Indices of the solved levels no other solved level dominates: for scales, in (length ↓,
/// margin ↑); for max_risks, in (length ↓, engagement probability ↓). Pure.
std::vector<std::size_t> riskParetoFront(const std::vector<RiskLevelOutcome>& levels, RiskSweepKind kind);

}  // namespace ezlift::study
