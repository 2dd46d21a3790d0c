#pragma once
/// \file planner_kind.h
/// The planners ezlift offers, named in one table: their names (on the command line, in path and
/// study files, in Python), their --help descriptions and their properties. OMPL-free, so the
/// command line's parser can use it. Everything here is immutable and thread-safe.

#include <string>
#include <vector>

namespace ezlift::planner {

/// One planner ezlift offers (makePlanner, planner_factory.h, creates it).
enum class PlannerKind {
  kRrtStar,          ///< OMPL's RRT* (the paper's planner)
  kInformedRrtStar,  ///< OMPL's Informed RRT*
  kSorrtStar,        ///< OMPL's SORRT*
  kBitStar,          ///< OMPL's BIT*
  kAbitStar,         ///< OMPL's ABIT*
  kAitStar,          ///< OMPL's AIT*
  kFmtStar,          ///< OMPL's FMT*
  kPrmStar,          ///< OMPL's PRM*
  kRrtConnect,       ///< ezlift's DubinsRRTConnect (its goal tree grows backward)
  kConnectRrtStar,   ///< ezlift's ConnectThenRRTstar: RRT-Connect's first path, then informed RRT*
  kHybridAStar,      ///< ezlift's DubinsHybridAStar
};

/// The row of the table for one planner.
struct PlannerKindInfo {
  PlannerKind kind;         ///< the planner
  const char* name;         ///< "rrtstar", as written on the command line and in files
  const char* help;         ///< --help remark after the name ("the paper's"), or ""
  bool anytime;             ///< keeps improving its solution until the budget is spent
  /// Needs planar-distance heuristics instead of Dubins lengths on this space (aitstar,
  /// sorrtstar; why: docs/planners.md). planPath gives them the objective of
  /// planner/src/planar_heuristic_path_length.h; the others get the exact forward Dubins length.
  bool planar_cost_heuristic;
  /// Runs as a portfolio of independent searches when PlanOptions::threads > 1 (docs/planners.md,
  /// "Threads"); the others take one thread.
  bool portfolio;
};

/// The names of the portfolio planners, the default first, as a list for messages
/// ("connect-rrtstar and rrtconnect").
std::string portfolioPlannerNames();

/// The planner of plan() and `ezlift plan` when none is named.
inline constexpr PlannerKind kDefaultPlannerKind = PlannerKind::kConnectRrtStar;

/// Every planner, in the order plannerNames() and error messages list them.
const std::vector<PlannerKindInfo>& plannerKinds();
/// The row of `kind`.
const PlannerKindInfo& plannerKindInfo(PlannerKind kind);
/// The row named `name`, or nullptr.
const PlannerKindInfo* findPlannerKind(const std::string& name);
/// The row named `name`; throws InputError(file, field, "unknown planner 'NAME' (known: rrtstar,
/// informed-rrtstar, ...)") for any other text.
const PlannerKindInfo& parsePlannerKind(const std::string& name, const std::string& file = "<argument>",
                                        const std::string& field = "--planner");
/// The name of `kind` ("rrtstar").
std::string plannerKindName(PlannerKind kind);
/// The names, comma-separated, in table order: "rrtstar, informed-rrtstar, ...".
std::string plannerNameList();
/// The --planner help: the default planner first, each name with its remark in parentheses.
std::string plannerHelp();

}  // namespace ezlift::planner
