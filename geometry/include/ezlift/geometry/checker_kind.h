#pragma once
/// \file checker_kind.h
/// The collision checkers ezlift offers by name, named in one table: their names (on the command
/// line, in path and study files, in Python, CollisionChecker::name()) and their --help texts.
/// Everything here is immutable and thread-safe.

#include <string>
#include <vector>

namespace ezlift::geometry {

/// One collision checker ezlift builds by name.
enum class CheckerKind {
  kAnalytic,  ///< geometry::AnalyticChecker: the certified analytic checks
  kMesh,      ///< meshes::MeshWorld: FCL over conservative zone meshes
};

/// The row of the table for one checker.
struct CheckerKindInfo {
  CheckerKind kind;  ///< the checker
  const char* name;  ///< "analytic", as written on the command line and in files
};

/// The checker used when none is named.
inline constexpr CheckerKind kDefaultCheckerKind = CheckerKind::kAnalytic;

/// Every checker, in the order messages list them.
const std::vector<CheckerKindInfo>& checkerKinds();
/// The row named `name`, or nullptr.
const CheckerKindInfo* findCheckerKind(const std::string& name);
/// The kind named `name`; throws InputError(file, field, "must be 'analytic' or 'mesh', got
/// 'NAME'") for any other text.
CheckerKind parseCheckerKind(const std::string& name, const std::string& file = "<argument>",
                             const std::string& field = "--checker");
/// The name of `kind` ("analytic").
std::string checkerKindName(CheckerKind kind);
/// The names, each in `quote`s, joined by `separator` except the last two, joined by `last`:
/// checkerNameList(", ", " or ", "'") = "'analytic' or 'mesh'".
std::string checkerNameList(const std::string& separator, const std::string& last, const std::string& quote = "");
/// The --checker help: "analytic (default) or mesh".
std::string checkerHelp();

}  // namespace ezlift::geometry
