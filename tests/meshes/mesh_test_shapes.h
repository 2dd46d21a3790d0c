#pragma once
// Shapes the mesh tests share (test_mesh_io, whose files are test_mesh_io.cpp and
// test_polyline_tube.cpp).
#include <cmath>
#include <vector>

#include <Eigen/Core>

namespace ezlift::mesh_test {

/// A helical polyline in the lifted frame: a left turn of radius 2 LU (ψ = arc / radius).
inline std::vector<Eigen::Vector3d> helix(const Eigen::Vector3d& centre, int n) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) {
    const double psi = 0.1 + 1.7 * i / (n - 1);
    p.push_back(centre + Eigen::Vector3d(2.0 * std::sin(psi), -2.0 * std::cos(psi), psi));
  }
  return p;
}

}  // namespace ezlift::mesh_test
