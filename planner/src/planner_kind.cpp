#include "ezlift/planner/planner_kind.h"

#include "ezlift/io/input_error.h"

namespace ezlift::planner {

const std::vector<PlannerKindInfo>& plannerKinds() {
  static const std::vector<PlannerKindInfo> table = {
      // kind, name, help, anytime, planar_cost_heuristic, portfolio
      {PlannerKind::kRrtStar, "rrtstar", "the paper's", true, false, false},
      {PlannerKind::kInformedRrtStar, "informed-rrtstar", "", true, false, false},
      {PlannerKind::kSorrtStar, "sorrtstar", "", true, true, false},
      {PlannerKind::kBitStar, "bitstar", "", true, false, false},
      {PlannerKind::kAbitStar, "abitstar", "", true, false, false},
      {PlannerKind::kAitStar, "aitstar", "", true, true, false},
      {PlannerKind::kFmtStar, "fmtstar", "", false, false, false},
      {PlannerKind::kPrmStar, "prmstar", "", true, false, false},
      {PlannerKind::kRrtConnect, "rrtconnect", "", false, false, true},
      {PlannerKind::kConnectRrtStar, "connect-rrtstar", "default: RRT-Connect's first path, then informed RRT*", true, false, true},
      {PlannerKind::kHybridAStar, "hybrid-astar", "", false, false, false},
  };
  return table;
}

const PlannerKindInfo& plannerKindInfo(PlannerKind kind) {
  for (const auto& row : plannerKinds()) {
    if (row.kind == kind) return row;
  }
  return plannerKinds().front();  // not reached: every kind has a row
}

const PlannerKindInfo* findPlannerKind(const std::string& name) {
  for (const auto& row : plannerKinds()) {
    if (name == row.name) return &row;
  }
  return nullptr;
}

const PlannerKindInfo& parsePlannerKind(const std::string& name, const std::string& file, const std::string& field) {
  if (const PlannerKindInfo* row = findPlannerKind(name)) return *row;
  throw InputError(file, field, "unknown planner '" + name + "' (known: " + plannerNameList() + ")");
}

std::string plannerKindName(PlannerKind kind) { return plannerKindInfo(kind).name; }

std::string plannerNameList() {
  std::string out;
  for (const auto& row : plannerKinds()) out += (out.empty() ? "" : ", ") + std::string(row.name);
  return out;
}

std::string portfolioPlannerNames() {
  std::vector<std::string> names;  // the default first, as plannerHelp lists it
  if (plannerKindInfo(kDefaultPlannerKind).portfolio) names.emplace_back(plannerKindName(kDefaultPlannerKind));
  for (const auto& row : plannerKinds()) {
    if (row.portfolio && row.kind != kDefaultPlannerKind) names.emplace_back(row.name);
  }
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  }
  return out;
}

std::string plannerHelp() {
  const auto entry = [](const PlannerKindInfo& row) {
    return std::string(row.name) + (*row.help ? std::string(" (") + row.help + ")" : std::string());
  };
  std::string out = entry(plannerKindInfo(kDefaultPlannerKind));
  for (const auto& row : plannerKinds()) {
    if (row.kind != kDefaultPlannerKind) out += ", " + entry(row);
  }
  return out;
}

}  // namespace ezlift::planner
