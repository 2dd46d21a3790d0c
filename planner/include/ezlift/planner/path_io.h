#pragma once
/// \file path_io.h
/// The path file: a plan's control sequence and its provenance, as JSON.
///
/// The fields are PathRecord's (example and meaning: docs/file_formats.md, "Path file"); `threads`
/// only when the plan ran more than one search (PlanResult::threads, in [2, kMaxPlanThreads]).
/// Angles in rad, lengths in LU, times in s. `segments` alone reproduce the path from `start`;
/// `waypoints` are the states at the segment junctions (start and end included), for reading.
/// The goal's heading is null for a free terminal heading; `risk` (solved paths) holds the
/// certified margins of path_risk.h against the nominal zones (null for +∞). All functions are
/// thread-safe.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ezlift/geometry/control_path.h"
#include "ezlift/geometry/path_risk.h"
#include "ezlift/geometry/scenario.h"
#include "ezlift/planner/plan.h"
#include "ezlift/planner/risk_level.h"

namespace ezlift::planner {

/// The contents of a path file.
struct PathRecord {
  std::string status = "no_solution";  ///< "solved" or "no_solution"
  geometry::ControlPath path;          ///< start, turn radius, segments (empty when not solved)
  geometry::Goal goal;                      ///< the scenario's goal (heading null = free)
  std::string planner;                      ///< planner name, e.g. "rrtstar"
  std::string checker;                      ///< checker name, "analytic" or "mesh"
  std::uint64_t seed = 0;                   ///< OMPL seed of the run
  std::optional<double> time_budget_s;      ///< s of wall-clock time (time-bounded runs)
  std::optional<std::uint64_t> iterations;  ///< planner iterations (iteration-bounded runs)
  std::optional<double> first_solution_s;   ///< s until the first solution, if any
  std::vector<CostSample> cost_history;     ///< anytime cost history
  std::uint64_t state_checks = 0;           ///< state validity queries
  std::uint64_t motion_checks = 0;          ///< motion checks
  /// The path's risk against the nominal zones (solved records written by ezlift; optional in
  /// files read back). Only margin, zone_margins and engagement_probability are stored.
  std::optional<geometry::PathRisk> risk;
  std::optional<double> range_scale;  ///< RiskLevel::range_scale, when not 1
  std::optional<double> max_risk;     ///< RiskLevel::max_risk, when set
  std::optional<std::uint64_t> threads;  ///< PlanResult::threads, when not 1
  // What the file states besides the segments (parsePathRecord keeps them so that they can be
  // checked against the segments, see path_record_check.h; pathRecordToJson recomputes them).
  bool goal_stated = false;                           ///< the file has "goal"
  std::optional<double> stated_length;                ///< "length" (null or absent: none)
  std::optional<std::vector<geometry::LiftedState>> stated_waypoints;  ///< "waypoints"
};

/// A record of a planning result. `scenario` is the nominal one (unscaled zones): the risk block
/// is computed against it, with the level's planning scales as probe scales so that the margins
/// of a path planned against scaled zones are proven to reach those scales.
PathRecord makePathRecord(const PlanResult& result, const geometry::Scenario& scenario, const PlanOptions& options,
                          const RiskLevel& level = {});

/// makePathRecord for a result planned against the zones of `level`, with its bound enforced: a
/// solved result whose certified engagement probability exceeds level.max_risk (impossible if
/// the scheme of risk_level.h holds) is marked not solved, with the reason in result.message,
/// and recorded as no_solution: such a path is never returned.
PathRecord makeRiskLevelRecord(PlanResult& result, const geometry::Scenario& nominal, const PlanOptions& options,
                               const RiskLevel& level);
/// JSON text of a record (numbers written exactly: reading it back gives the same doubles).
std::string pathRecordToJson(const PathRecord& record);

/// Parses a path file strictly (unknown keys, wrong types, non-finite numbers, bad turn letters,
/// negative lengths: ezlift::InputError naming `source_name`, the field and the reason).
PathRecord parsePathRecord(const std::string& json_text, const std::string& source_name);

/// Reads and parses a path file (InputError for missing/unreadable/empty files).
PathRecord loadPathRecord(const std::string& path);

/// Writes atomically (temporary file + rename).
void savePathRecord(const PathRecord& record, const std::string& path);

}  // namespace ezlift::planner
