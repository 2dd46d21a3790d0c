#pragma once
/// \file triangle_mesh.h
/// An indexed triangle mesh in the lifted frame, and closed-mesh validation.

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ezlift::meshes {

/// Indexed triangle mesh. Vertices are in the lifted frame: (x LU, y LU, ψ rad), unscaled.
/// Triangles are counter-clockwise seen from outside (normals point out of the solid).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;      ///< (x LU, y LU, ψ rad)
  std::vector<std::array<int, 3>> triangles;  ///< indices into `vertices`, CCW from outside
};

/// A mesh that is not a valid closed solid, or a failure building/using one. what() is a
/// one-line message naming the mesh and the reason.
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws MeshError unless the mesh is a valid closed solid: indices in range, no degenerate
/// (zero-area) triangle, every undirected edge shared by exactly two triangles which traverse it
/// in opposite directions (watertight, consistently oriented), and positive signed volume
/// (outward orientation). `name` is used in the message.
void validateClosedMesh(const TriangleMesh& mesh, const std::string& name);

/// Signed volume (LU²·rad) by the divergence theorem; positive for outward orientation.
/// Both functions are pure and thread-safe.
double signedVolume(const TriangleMesh& mesh);

}  // namespace ezlift::meshes
