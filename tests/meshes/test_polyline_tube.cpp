// The tube mesher around a polyline (meshes/mesh_io.h's tubeAroundPolyline, in
// meshes/src/polyline_tube.cpp): prisms, bent tubes, bad input. Part of the test_mesh_io program
// (tests/CMakeLists.txt).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "ezlift/geometry/angle.h"
#include "ezlift/meshes/mesh_io.h"
#include "ezlift/meshes/triangle_mesh.h"
#include "meshes/mesh_test_shapes.h"

using Eigen::Vector3d;
using ezlift::geometry::kPi;
using ezlift::meshes::MeshError;
using ezlift::meshes::signedVolume;
using ezlift::meshes::TriangleMesh;
using ezlift::meshes::tubeAroundPolyline;
using ezlift::meshes::validateClosedMesh;
using ezlift::mesh_test::helix;

namespace {

double distanceToPolyline(const std::vector<Vector3d>& p, const Vector3d& q) {
  double best = INFINITY;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const Vector3d d = p[i + 1] - p[i];
    const double t = std::clamp((q - p[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p[i] + t * d - q).norm());
  }
  return best;
}

TEST(Tube, StraightTubeIsAPrism) {
  const std::vector<Vector3d> pts = {Vector3d(0, 0, 0), Vector3d(0, 0, 1), Vector3d(0, 0, 3)};
  const TriangleMesh t = tubeAroundPolyline(pts, 0.5, 64);
  EXPECT_NO_THROW(validateClosedMesh(t, "tube"));
  EXPECT_EQ(t.vertices.size(), 3u * 64 + 2);
  EXPECT_EQ(t.triangles.size(), 2u * 64 * 2 + 2 * 64);
  // Regular 64-gon prism: area (n/2) r² sin(2π/n) times length.
  EXPECT_NEAR(signedVolume(t), 32 * 0.25 * std::sin(2 * kPi / 64) * 3.0, 1e-12);
  for (std::size_t i = 0; i < 3 * 64; ++i) EXPECT_NEAR(distanceToPolyline(pts, t.vertices[i]), 0.5, 1e-12);
}

TEST(Tube, BentTubeKeepsItsRadius) {
  const std::vector<Vector3d> pts = helix(Vector3d(0, 0, 0), 30);
  const double r = 0.05;
  const TriangleMesh t = tubeAroundPolyline(pts, r, 12);
  EXPECT_NO_THROW(validateClosedMesh(t, "tube"));
  EXPECT_GT(signedVolume(t), 0.0);
  for (std::size_t i = 0; i < pts.size() * 12; ++i) {
    const double d = distanceToPolyline(pts, t.vertices[i]);
    EXPECT_GT(d, r * (1 - 1e-9));
    EXPECT_LT(d, r * 1.01);  // miter joints: the section keeps the radius
  }
  // A right-angle corner, a doubling back and duplicate points still give a closed mesh.
  EXPECT_NO_THROW(validateClosedMesh(
      tubeAroundPolyline({Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(1, 0, 0), Vector3d(1, 1, 0),
                          Vector3d(1, 1, 1), Vector3d(1, 1, -1)}, 0.1),
      "corners"));
}

TEST(Tube, RejectsBadInput) {
  const std::vector<Vector3d> two = {Vector3d(0, 0, 0), Vector3d(1, 0, 0)};
  EXPECT_THROW(tubeAroundPolyline(two, 0.0), MeshError);
  EXPECT_THROW(tubeAroundPolyline(two, NAN), MeshError);
  EXPECT_THROW(tubeAroundPolyline(two, 0.1, 2), MeshError);
  EXPECT_THROW(tubeAroundPolyline({Vector3d(1, 1, 1), Vector3d(1, 1, 1)}, 0.1), MeshError);
  EXPECT_THROW(tubeAroundPolyline({Vector3d(0, 0, 0), Vector3d(NAN, 0, 0)}, 0.1), MeshError);
}

}  // namespace
