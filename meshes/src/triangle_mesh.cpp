#include "ezlift/meshes/triangle_mesh.h"

#include <cmath>
#include <cstdint>
#include <unordered_map>

#include <Eigen/Geometry>

namespace ezlift::meshes {

double signedVolume(const TriangleMesh& mesh) {
  double six_v = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

void validateClosedMesh(const TriangleMesh& mesh, const std::string& name) {
  const auto fail = [&](const std::string& why) { throw MeshError("mesh '" + name + "': " + why); };
  if (mesh.vertices.empty() || mesh.triangles.empty()) fail("empty mesh");
  if (mesh.vertices.size() > static_cast<std::size_t>(INT32_MAX)) fail("too many vertices");
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) fail("non-finite vertex coordinate");
  }
  const auto n = static_cast<std::int64_t>(mesh.vertices.size());
  // Directed edge (a → b) → number of uses. A closed, consistently oriented 2-manifold uses each
  // directed edge exactly once and its reverse exactly once.
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(mesh.triangles.size() * 3);
  const auto key = [](std::int64_t a, std::int64_t b) {
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
  };
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= n) fail("triangle " + std::to_string(i) + " has an index out of range");
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      fail("triangle " + std::to_string(i) + " repeats a vertex");
    }
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const double area2 = (b - a).cross(c - a).norm();
    const double scale = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
    if (!(area2 > 1e-14 * scale) || scale == 0.0) {
      fail("triangle " + std::to_string(i) + " is degenerate (zero area)");
    }
    for (int k = 0; k < 3; ++k) {
      if (++directed[key(t[k], t[(k + 1) % 3])] > 1) {
        fail("edge " + std::to_string(t[k]) + "-" + std::to_string(t[(k + 1) % 3]) +
             " is used twice in the same direction (inconsistent orientation or non-manifold)");
      }
    }
  }
  for (const auto& [k, count] : directed) {
    (void)count;
    const std::uint64_t reverse = (k << 32) | (k >> 32);
    if (directed.find(reverse) == directed.end()) {
      fail("edge " + std::to_string(k >> 32) + "-" + std::to_string(k & 0xffffffffu) +
           " has no opposite half-edge (mesh not watertight)");
    }
  }
  if (!(signedVolume(mesh) > 0.0)) fail("non-positive volume (inward orientation)");
}

}  // namespace ezlift::meshes
