// tubeAroundPolyline (mesh_io.h): the closed tube drawn around an exported path.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ezlift/geometry/angle.h"
#include "ezlift/meshes/mesh_io.h"
#include "mesh_io_detail.h"

namespace ezlift::meshes {

using geometry::kPi;

std::vector<Eigen::Vector3d> detail::dropDuplicatePoints(const std::vector<Eigen::Vector3d>& points,
                                                         const std::string& what) {
  for (const auto& p : points) {
    if (!p.allFinite()) throw MeshError("mesh '" + what + "': non-finite point");
  }
  double extent = 0.0;
  for (const auto& p : points) extent = std::max(extent, (p - points.front()).norm());
  const double tol = 1e-12 * extent;
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : points) {
    if (out.empty() || (p - out.back()).norm() > tol) out.push_back(p);
  }
  if (out.size() < 2 || extent == 0.0) {
    throw MeshError("mesh '" + what + "': a polyline needs at least two distinct points");
  }
  return out;
}


using namespace detail;

namespace {

/// Any unit vector perpendicular to unit n.
Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& n) {
  Eigen::Index axis = 0;
  n.cwiseAbs().minCoeff(&axis);
  return n.cross(Eigen::Vector3d::Unit(axis)).normalized();
}

/// u turned by the minimal rotation that takes the direction of a to that of b (a, b non-zero):
/// what Eigen::Quaterniond::FromTwoVectors(a, b) * u computes, written out because that
/// function instantiates a JacobiSVD (for the half-turn case) that took ~24 CPU-s of this
/// file's compilation under the sanitizers and ~12 s under g++ (docs/ci_time.md). For a and b
/// (nearly) opposite, the half turn is about anyPerpendicular(a) instead of the SVD's axis.
Eigen::Vector3d rotateMinimally(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                const Eigen::Vector3d& u) {
  const Eigen::Vector3d v0 = a.normalized();
  const Eigen::Vector3d v1 = b.normalized();
  const double c = v1.dot(v0);
  Eigen::Vector3d q_vec;  // the rotation's unit quaternion (q_w, q_vec)
  double q_w = 0.0;
  if (c < -1.0 + 1e-12) {  // Eigen's dummy_precision<double>()
    const double w2 = (1.0 + std::max(c, -1.0)) * 0.5;
    q_w = std::sqrt(w2);
    q_vec = anyPerpendicular(v0) * std::sqrt(1.0 - w2);
  } else {
    const double s = std::sqrt((1.0 + c) * 2.0);
    q_vec = v0.cross(v1) * (1.0 / s);
    q_w = s * 0.5;
  }
  // Eigen's quaternion-vector product.
  Eigen::Vector3d uv = q_vec.cross(u);
  uv += uv;
  return u + q_w * uv + q_vec.cross(uv);
}

}  // namespace

TriangleMesh tubeAroundPolyline(const std::vector<Eigen::Vector3d>& points, double radius,
                                int sides) {
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw MeshError("mesh 'tube': radius must be positive and finite");
  }
  if (sides < 3) throw MeshError("mesh 'tube': needs at least 3 sides");
  const std::vector<Eigen::Vector3d> p = dropDuplicatePoints(points, "tube");
  const std::size_t n = p.size();
  const auto s = static_cast<std::size_t>(sides);

  std::vector<Eigen::Vector3d> tangent(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) tangent[i] = (p[i + 1] - p[i]).normalized();

  TriangleMesh mesh;
  mesh.vertices.reserve(n * s + 2);
  Eigen::Vector3d normal_prev = tangent[0];
  Eigen::Vector3d u = anyPerpendicular(tangent[0]);
  for (std::size_t k = 0; k < n; ++k) {
    // Ring plane normal: the bisector of the adjacent segments (the segment itself at the ends).
    Eigen::Vector3d normal;
    Eigen::Vector3d turn = Eigen::Vector3d::Zero();  // in-plane direction of the bend
    double miter = 1.0;                              // stretch along `turn`
    if (k == 0) {
      normal = tangent.front();
    } else if (k == n - 1) {
      normal = tangent.back();
    } else {
      const Eigen::Vector3d bis = tangent[k - 1] + tangent[k];
      if (bis.norm() < 1e-6) {
        normal = tangent[k - 1];  // the polyline doubles back: no well-defined bisector
      } else {
        normal = bis.normalized();
        const Eigen::Vector3d d = tangent[k] - tangent[k - 1];
        if (d.norm() > 1e-12) {
          turn = d.normalized();
          // The joint section of two cylinders of radius r is an ellipse with semi-axis
          // r / cos(θ/2) along the bend; cap the stretch at 2 for very sharp bends.
          miter = 1.0 / std::max(normal.dot(tangent[k]), 0.5);
        }
      }
    }
    // Carry the frame along with the minimal rotation (no twist).
    u = rotateMinimally(normal_prev, normal, u);
    u = (u - u.dot(normal) * normal);
    u = u.norm() < 1e-9 ? anyPerpendicular(normal) : u.normalized();
    const Eigen::Vector3d v = normal.cross(u);
    normal_prev = normal;
    for (std::size_t j = 0; j < s; ++j) {
      const double a = 2.0 * kPi * static_cast<double>(j) / static_cast<double>(s);
      Eigen::Vector3d c = std::cos(a) * u + std::sin(a) * v;
      c += (miter - 1.0) * c.dot(turn) * turn;
      mesh.vertices.push_back(p[k] + radius * c);
    }
  }
  const int start_cap = static_cast<int>(n * s);
  const int end_cap = start_cap + 1;
  mesh.vertices.push_back(p.front());
  mesh.vertices.push_back(p.back());

  const auto idx = [s](std::size_t ring, std::size_t j) { return static_cast<int>(ring * s + j % s); };
  mesh.triangles.reserve(2 * s * (n - 1) + 2 * s);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    for (std::size_t j = 0; j < s; ++j) {
      // Rings go counter-clockwise about the direction of travel: these face outwards.
      mesh.triangles.push_back({idx(k, j), idx(k, j + 1), idx(k + 1, j + 1)});
      mesh.triangles.push_back({idx(k, j), idx(k + 1, j + 1), idx(k + 1, j)});
    }
  }
  for (std::size_t j = 0; j < s; ++j) {
    mesh.triangles.push_back({start_cap, idx(0, j + 1), idx(0, j)});
    mesh.triangles.push_back({end_cap, idx(n - 1, j), idx(n - 1, j + 1)});
  }
  validateClosedMesh(mesh, "tube");
  return mesh;
}

}  // namespace ezlift::meshes
