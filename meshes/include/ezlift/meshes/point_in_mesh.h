#pragma once
/// \file point_in_mesh.h
/// Exact-predicate point-in-solid test for a closed triangle mesh. FCL's mesh collision only sees
/// surfaces; this answers "is this point inside the solid?".

#include <memory>

#include <Eigen/Core>

#include "ezlift/meshes/triangle_mesh.h"

namespace ezlift::meshes {

/// Point-in-solid locator over one closed mesh (ray parity along +x with an acceleration grid
/// on the (y, ψ) projection; consistent tie-breaking so rays through edges or vertices count
/// once). Immutable after construction; contains() is const and thread-safe.
class PointInMesh {
 public:
  /// Throws MeshError unless validateClosedMesh(mesh) passes.
  explicit PointInMesh(const TriangleMesh& mesh, const std::string& name = "mesh");
  ~PointInMesh();
  /// Movable (the moved-from locator may only be destroyed or assigned to).
  PointInMesh(PointInMesh&&) noexcept;
  /// Move assignment.
  PointInMesh& operator=(PointInMesh&&) noexcept;

  /// True iff `p` (lifted frame) lies inside the closed solid. Points exactly on the surface may
  /// answer either way. Non-finite points answer false.
  bool contains(const Eigen::Vector3d& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ezlift::meshes
