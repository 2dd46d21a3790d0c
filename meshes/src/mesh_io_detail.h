#pragma once
// Private to ezlift::meshes: what the mesh I/O sources (mesh_export.cpp, mesh_import.cpp,
// mesh_input_guards.cpp) share.

#include <cstddef>
#include <filesystem>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace ezlift::meshes::detail {

inline constexpr const char* kOutputField = "--output";
inline constexpr const char* kFileField = "<file>";
/// The most bytes read from a pipe or device given as a mesh file.
inline constexpr std::size_t kMaxStreamedMeshBytes = std::size_t{1} << 30;

/// assimp's error text on one line (its messages end in a newline): line breaks and tabs become
/// spaces, trailing spaces go.
inline std::string assimpMessage(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

inline std::string errnoText(int err) { return std::error_code(err, std::generic_category()).message(); }

/// Removes a temporary directory and everything in it unless released.
class TempDirGuard {
 public:
  explicit TempDirGuard(std::filesystem::path dir) : dir_(std::move(dir)) {}
  TempDirGuard(const TempDirGuard&) = delete;
  TempDirGuard& operator=(const TempDirGuard&) = delete;
  ~TempDirGuard() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

/// Checks the points are finite and drops consecutive near-duplicates (closer than 1e-12 × the
/// polyline's extent); throws MeshError naming `what` unless two distinct points remain
/// (polyline_tube.cpp).
std::vector<Eigen::Vector3d> dropDuplicatePoints(const std::vector<Eigen::Vector3d>& points, const std::string& what);

}  // namespace ezlift::meshes::detail
