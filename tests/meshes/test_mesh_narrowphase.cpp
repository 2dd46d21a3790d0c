// The mesh world's internal narrowphase and broadphase against independent oracles:
// segment–triangle distance against a ternary search on a convex function, the BVH capsule
// query (over FCL's tree and over its single-precision copy) against brute force over every
// triangle, the footprint grid against brute force.
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBB.h>

#include "capsule_mesh_query.h"
#include "compact_obb_tree.h"
#include "footprint_grid.h"
#include "ezlift/geometry/engagement_zone.h"
#include "ezlift/meshes/cardioid_mesher.h"
#include "test_case_count.h"

using Eigen::Vector3d;
using namespace ezlift;
using namespace ezlift::meshes;

namespace {

// Point–triangle distance, formulated differently from the library: project on the plane, keep
// the projection if its barycentric coordinates are all ≥ 0, else the nearest of the three edges.
double oraclePointSegment(const Vector3d& x, const Vector3d& a, const Vector3d& b) {
  const Vector3d d = b - a;
  const double t = std::clamp(d.dot(x - a) / d.squaredNorm(), 0.0, 1.0);
  return (x - (a + t * d)).norm();
}
double oraclePointTriangle(const Vector3d& x, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d n = (b - a).cross(c - a).normalized();
  const Vector3d y = x - n * n.dot(x - a);
  const double area = (b - a).cross(c - a).dot(n);
  const double u = (c - b).cross(y - b).dot(n) / area, v = (a - c).cross(y - c).dot(n) / area;
  if (u >= 0.0 && v >= 0.0 && u + v <= 1.0) return std::abs(n.dot(x - a));
  return std::min({oraclePointSegment(x, a, b), oraclePointSegment(x, b, c), oraclePointSegment(x, c, a)});
}
// The distance from p + t(q − p) to a convex set is convex in t: ternary search finds its minimum.
double oracleSegmentTriangle(const Vector3d& p, const Vector3d& q, const Vector3d& a, const Vector3d& b,
                             const Vector3d& c) {
  const auto f = [&](double t) { return oraclePointTriangle(p + t * (q - p), a, b, c); };
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
    if (f(m1) <= f(m2)) hi = m2; else lo = m1;
  }
  return std::min({f(0.0), f(1.0), f(0.5 * (lo + hi))});
}

Vector3d randomPoint(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

std::shared_ptr<fcl::BVHModel<fcl::OBB<double>>> bvhOf(const TriangleMesh& mesh) {
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBB<double>>>();
  std::vector<fcl::Triangle> tris;
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(mesh.vertices.size()));
  bvh->addSubModel(mesh.vertices, tris);
  bvh->endModel();
  return bvh;
}

}  // namespace

TEST(MeshNarrowphase, SegmentTriangleDistanceMatchesOracle) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int pierced = 0, parallel = 0;
  for (int i = 0; i < ezlift::test::caseCount(20000); ++i) {
    const Vector3d a = randomPoint(rng, 1.0), b = randomPoint(rng, 1.0), c = randomPoint(rng, 1.0);
    if ((b - a).cross(c - a).norm() < 1e-3) continue;
    Vector3d p = randomPoint(rng, 1.5), q = randomPoint(rng, 1.5);
    switch (i % 4) {
      case 1: {  // through the triangle
        const double s = u01(rng), t = u01(rng) * (1.0 - s);
        const Vector3d x = a + s * (b - a) + t * (c - a);
        q = x + (x - p) * u01(rng);
        break;
      }
      case 2: {  // parallel to an edge, at a small offset
        const Vector3d n = (b - a).cross(c - a).normalized();
        p = a + 1e-3 * n + 0.3 * (c - a) * u01(rng);
        q = p + (b - a) * (0.5 + u01(rng));
        ++parallel;
        break;
      }
      case 3:  // short segments
        q = p + randomPoint(rng, 0.01);
        break;
      default:
        break;
    }
    const double exact = std::sqrt(meshes::detail::segmentTriangleDistanceSquared(p, q, a, b, c));
    const double oracle = oracleSegmentTriangle(p, q, a, b, c);
    if (oracle < 1e-12) ++pierced;
    ASSERT_NEAR(exact, oracle, 1e-9) << "case " << i;
  }
  EXPECT_GT(pierced, ezlift::test::caseCount(1000));
  EXPECT_GT(parallel, ezlift::test::caseCount(1000));
}

TEST(MeshNarrowphase, CapsuleQueryOverBvhEqualsBruteForce) {
  const auto zone = geometry::EngagementZone::cardioid({0.4, 0.6}, 0.15);
  const TriangleMesh mesh = meshZone(zone, ZoneMeshOptions{1e-2}).mesh;
  const auto bvh = bvhOf(mesh);
  // The compact copy at every leaf size gives the same answers as FCL's tree.
  const meshes::detail::CompactObbTree one(*bvh, 1), four(*bvh), sixteen(*bvh, 16);
  EXPECT_EQ(one.size(), static_cast<std::size_t>(bvh->getNumBVs()));  // FCL's nodes, one for one
  EXPECT_LT(sixteen.size(), four.size());
  EXPECT_LT(four.size(), one.size());
  for (const auto* tree : {&one, &four, &sixteen}) {
    EXPECT_EQ(tree->triangles(), mesh.triangles.size());
  }
  EXPECT_THROW(meshes::detail::CompactObbTree(*bvh, 0), std::invalid_argument);
  EXPECT_THROW(meshes::detail::CompactObbTree(*bvh, 17), std::invalid_argument);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(0.2, 0.6), uy(0.4, 0.8), uz(-0.1, 6.4), ul(-0.05, 0.05), ur(0.0, 3e-3);
  int touching = 0, clear = 0;
  for (int i = 0; i < ezlift::test::caseCount(3000); ++i) {
    const Vector3d p(ux(rng), uy(rng), uz(rng));
    const Vector3d q = p + Vector3d(ul(rng), ul(rng), 4.0 * ul(rng));
    const double r = (i % 3 == 0) ? 1e-6 : ur(rng);
    double brute = HUGE_VAL;
    for (const auto& t : mesh.triangles) {
      brute = std::min(brute, std::sqrt(meshes::detail::segmentTriangleDistanceSquared(
                                  p, q, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]])));
    }
    const bool hit = meshes::detail::capsuleTouchesMesh(*bvh, p, q, r);
    for (const auto* tree : {&one, &four, &sixteen}) {
      ASSERT_EQ(tree->capsuleTouches(p, q, r), hit) << "case " << i << ", " << tree->size() << " nodes";
    }
    if (brute <= r) {
      ASSERT_TRUE(hit) << "missed a touching capsule, case " << i;
      ++touching;
    } else if (brute > r + 1e-8) {
      ASSERT_FALSE(hit) << "case " << i;
      ++clear;
    }
  }
  EXPECT_GT(touching, ezlift::test::caseCount(200));
  EXPECT_GT(clear, ezlift::test::caseCount(300));
}

TEST(MeshNarrowphase, CompactTreeEqualsBruteForceAtTheThreshold) {
  // The single-precision node copy must never prune a triangle within reach: capsules whose
  // radius is the exact distance to the mesh times (1 ± 1e-9), far from the origin (rounding of
  // the float centres grows with the coordinates: x, y up to ~30 LU as at N = 1000).
  for (const Eigen::Vector2d& centre : {Eigen::Vector2d(0.4, 0.6), Eigen::Vector2d(25.4, 31.6)}) {
    const auto zone = geometry::EngagementZone::cardioid(centre, 0.15);
    const TriangleMesh mesh = meshZone(zone, ZoneMeshOptions{1e-2}).mesh;
    const auto bvh = bvhOf(mesh);
    const meshes::detail::CompactObbTree tree(*bvh);  // the mesh world's leaf size
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-0.2, 0.2), uz(-0.1, 6.4), ul(-0.05, 0.05);
    int in_reach = 0, out_of_reach = 0;
    for (int i = 0; i < ezlift::test::caseCount(4000); ++i) {
      const Vector3d p(centre.x() + u(rng), centre.y() + u(rng), uz(rng));
      const Vector3d q = p + Vector3d(ul(rng), ul(rng), 4.0 * ul(rng));
      double brute = HUGE_VAL;
      for (const auto& t : mesh.triangles) {
        brute = std::min(brute, std::sqrt(meshes::detail::segmentTriangleDistanceSquared(
                                    p, q, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]])));
      }
      if (brute == 0.0) continue;  // pierces: any radius hits
      // Past the allowance: radius + 1e-9 just reaches (or just misses) the nearest triangle.
      const double reach = brute - meshes::detail::kCapsuleAllowance;
      if (reach <= 0.0) continue;
      const double r_in = reach * (1 + 1e-9), r_out = reach * (1 - 1e-9);
      ASSERT_TRUE(meshes::detail::capsuleTouchesMesh(*bvh, p, q, r_in)) << "FCL's tree: case " << i;
      ASSERT_TRUE(tree.capsuleTouches(p, q, r_in)) << "pruned a triangle in reach, case " << i;
      ASSERT_EQ(tree.capsuleTouches(p, q, r_out), meshes::detail::capsuleTouchesMesh(*bvh, p, q, r_out)) << "case " << i;
      ASSERT_FALSE(tree.capsuleTouches(p, q, 0.5 * reach)) << "case " << i;
      ++in_reach;
      if (!tree.capsuleTouches(p, q, r_out)) ++out_of_reach;
    }
    EXPECT_GT(in_reach, ezlift::test::caseCount(3000));
    EXPECT_GT(out_of_reach, ezlift::test::caseCount(3000));
  }
}

TEST(MeshBroadphase, FootprintGridEqualsBruteForce) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 7.0), w(0.0, 0.6), tiny(0.0, 1e-3);
  std::vector<meshes::detail::PlanarBox> boxes;
  for (int i = 0; i < 500; ++i) {
    const double x = u(rng), y = u(rng), wx = (i % 50 == 0) ? 5.0 : w(rng), wy = (i % 7 == 0) ? 0.0 : w(rng);
    boxes.push_back({x, y, x + wx, y + wy});
  }
  const meshes::detail::FootprintGrid grid(boxes);
  for (int i = 0; i < 20000; ++i) {
    const double x = u(rng) - 1.0, y = u(rng) - 1.0;
    const double wx = (i % 2) ? 0.0 : ((i % 10 == 0) ? 3.0 * w(rng) : tiny(rng)), wy = (i % 2) ? 0.0 : w(rng);
    std::vector<int> expected, got;
    for (int k = 0; k < static_cast<int>(boxes.size()); ++k) {
      if (boxes[k].overlaps({x, y, x + wx, y + wy})) expected.push_back(k);
    }
    grid.query(x, y, x + wx, y + wy, [&](int k) {
      got.push_back(k);
      return true;
    });
    ASSERT_EQ(got, expected) << "query " << i;
  }
  // Exactly on a box's edge counts (closed boxes), NaN visits nothing.
  int n = 0;
  grid.query(boxes[1].x1, boxes[1].y1, boxes[1].x1, boxes[1].y1, [&](int k) { n += (k == 1); return true; });
  EXPECT_EQ(n, 1);
  grid.query(NAN, 0.0, NAN, 0.0, [&](int) { ADD_FAILURE() << "visited on NaN"; return true; });
}
