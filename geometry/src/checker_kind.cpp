#include "ezlift/geometry/checker_kind.h"

#include "ezlift/io/input_error.h"

namespace ezlift::geometry {

const std::vector<CheckerKindInfo>& checkerKinds() {
  static const std::vector<CheckerKindInfo> table = {
      {CheckerKind::kAnalytic, "analytic"},
      {CheckerKind::kMesh, "mesh"},
  };
  return table;
}

const CheckerKindInfo* findCheckerKind(const std::string& name) {
  for (const auto& row : checkerKinds()) {
    if (name == row.name) return &row;
  }
  return nullptr;
}

CheckerKind parseCheckerKind(const std::string& name, const std::string& file, const std::string& field) {
  if (const CheckerKindInfo* row = findCheckerKind(name)) return row->kind;
  throw InputError(file, field, "must be " + checkerNameList(", ", " or ", "'") + ", got '" + name + "'");
}

std::string checkerKindName(CheckerKind kind) {
  for (const auto& row : checkerKinds()) {
    if (row.kind == kind) return row.name;
  }
  return "";  // not reached: every kind has a row
}

std::string checkerNameList(const std::string& separator, const std::string& last, const std::string& quote) {
  const auto& rows = checkerKinds();
  std::string out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i > 0) out += i + 1 == rows.size() ? last : separator;
    out += quote + rows[i].name + quote;
  }
  return out;
}

std::string checkerHelp() {
  const auto& rows = checkerKinds();
  std::string out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i > 0) out += i + 1 == rows.size() ? " or " : ", ";
    out += rows[i].name;
    if (rows[i].kind == kDefaultCheckerKind) out += " (default)";
  }
  return out;
}

}  // namespace ezlift::geometry
