// PointInMesh against a brute-force generalized-winding-number oracle, with rays through edges
// and vertices exactly, plus speed and thread-safety on a zone mesh.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/engagement_zone.h"
#include "test_case_count.h"
#include "ezlift/meshes/cardioid_mesher.h"
#include "ezlift/meshes/point_in_mesh.h"

using ezlift::geometry::kTwoPi;
using ezlift::meshes::MeshError;
using ezlift::meshes::PointInMesh;
using ezlift::meshes::TriangleMesh;

namespace {

// Generalized winding number: Σ solid angles / 4π (Van Oosterom–Strackee). 1 inside, 0 outside,
// fractional only on the surface.
double windingNumber(const TriangleMesh& m, const Eigen::Vector3d& p) {
  double sum = 0.0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[static_cast<std::size_t>(t[0])] - p;
    const Eigen::Vector3d b = m.vertices[static_cast<std::size_t>(t[1])] - p;
    const Eigen::Vector3d c = m.vertices[static_cast<std::size_t>(t[2])] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2.0 * std::atan2(num, den);
  }
  return sum / (4.0 * M_PI);
}

// Axis-aligned box [lo, hi] with each face split into k × k squares, two triangles each
// (alternating diagonals), outward and counter-clockwise.
TriangleMesh subdividedBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int k) {
  TriangleMesh m;
  std::vector<int> index((k + 1) * (k + 1) * (k + 1), -1);
  const auto vid = [&](int i, int j, int l) {
    int& slot = index[static_cast<std::size_t>((i * (k + 1) + j) * (k + 1) + l)];
    if (slot < 0) {
      slot = static_cast<int>(m.vertices.size());
      m.vertices.emplace_back(lo.x() + (hi.x() - lo.x()) * i / k, lo.y() + (hi.y() - lo.y()) * j / k,
                              lo.z() + (hi.z() - lo.z()) * l / k);
    }
    return slot;
  };
  // For each axis and side, walk the face grid (s, t) with outward orientation.
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      for (int s = 0; s < k; ++s) {
        for (int t = 0; t < k; ++t) {
          int q[4];
          const int ss[4] = {s, s + 1, s + 1, s};
          const int tt[4] = {t, t, t + 1, t + 1};
          for (int c = 0; c < 4; ++c) {
            int ijk[3];
            ijk[axis] = side * k;
            ijk[(axis + 1) % 3] = ss[c];
            ijk[(axis + 2) % 3] = tt[c];
            q[c] = vid(ijk[0], ijk[1], ijk[2]);
          }
          // (axis+1, axis+2) is right-handed with normal +axis: keep the order on the + side.
          if (side == 0) std::swap(q[1], q[3]);
          if ((s + t) % 2 == 0) {
            m.triangles.push_back({q[0], q[1], q[2]});
            m.triangles.push_back({q[0], q[2], q[3]});
          } else {
            m.triangles.push_back({q[0], q[1], q[3]});
            m.triangles.push_back({q[1], q[2], q[3]});
          }
        }
      }
    }
  }
  return m;
}

TriangleMesh tetrahedron() {
  return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
}

TriangleMesh octahedron() {
  TriangleMesh m;
  m.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int sx : {0, 1}) {
    for (int sy : {2, 3}) {
      for (int sz : {4, 5}) {
        std::array<int, 3> t{sx, sy, sz};
        const Eigen::Vector3d n = (m.vertices[sy] - m.vertices[sx]).cross(m.vertices[sz] - m.vertices[sx]);
        if (n.dot(m.vertices[sx] + m.vertices[sy] + m.vertices[sz]) < 0) std::swap(t[1], t[2]);
        m.triangles.push_back(t);
      }
    }
  }
  return m;
}

// A non-convex closed mesh: a torus around the ψ axis (major radius R, minor r), nu × nv quads.
TriangleMesh torus(double big_r, double small_r, int nu, int nv) {
  TriangleMesh m;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const double u = kTwoPi * i / nu, v = kTwoPi * j / nv;
      m.vertices.emplace_back((big_r + small_r * std::cos(v)) * std::cos(u), (big_r + small_r * std::cos(v)) * std::sin(u),
                              small_r * std::sin(v));
    }
  }
  const auto id = [&](int i, int j) { return ((i + nu) % nu) * nv + (j + nv) % nv; };
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

// Distance from p to the triangle abc (closest point by regions of the triangle).
double pointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  }
  const double den = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * den) + ac * (vc * den))).norm();
}

double surfaceDistance(const TriangleMesh& m, const Eigen::Vector3d& p) {
  double best = HUGE_VAL;
  for (const auto& t : m.triangles) {
    best = std::min(best, pointTriangleDistance(p, m.vertices[static_cast<std::size_t>(t[0])],
                                                m.vertices[static_cast<std::size_t>(t[1])],
                                                m.vertices[static_cast<std::size_t>(t[2])]));
  }
  return best;
}

// Compares with the winding number on `points`, skipping points on the surface (within 1e-12
// of it, where either answer is allowed). Returns the number compared.
int compareWithOracle(const TriangleMesh& m, const std::vector<Eigen::Vector3d>& points, const char* label) {
  PointInMesh pim(m, label);
  int compared = 0, mismatches = 0;
  for (const auto& p : points) {
    if (surfaceDistance(m, p) < 1e-12) continue;  // on the surface: either answer is fine
    const double w = windingNumber(m, p);
    if (std::abs(w - std::round(w)) > 1e-6) {
      ADD_FAILURE() << label << ": winding number " << w << " off the surface";
      continue;
    }
    const bool expected = std::lround(w) % 2 != 0;
    ++compared;
    if (pim.contains(p) != expected) {
      if (++mismatches <= 5) ADD_FAILURE() << label << ": point (" << p.transpose() << ") winding " << w;
    }
  }
  EXPECT_EQ(mismatches, 0) << label;
  return compared;
}

std::vector<Eigen::Vector3d> randomPoints(const TriangleMesh& m, int n, std::uint64_t seed, double pad) {
  Eigen::Vector3d lo = m.vertices[0], hi = m.vertices[0];
  for (const auto& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = lo[k] - pad + (hi[k] - lo[k] + 2 * pad) * u(rng);
    out.push_back(p);
  }
  return out;
}

// Points whose (y, ψ) are exactly those of a vertex, or of a point on an edge, of the mesh (the
// ray then passes exactly through that vertex or very nearly through the edge), random x.
std::vector<Eigen::Vector3d> degeneratePoints(const TriangleMesh& m, int n, std::uint64_t seed) {
  Eigen::Vector3d lo = m.vertices[0], hi = m.vertices[0];
  for (const auto& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> pv(0, m.vertices.size() - 1), pt(0, m.triangles.size() - 1);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d q;
    if (i % 2 == 0) {
      q = m.vertices[pv(rng)];
    } else {
      const auto& t = m.triangles[pt(rng)];
      const double s = (i % 4 == 1) ? 0.5 : u(rng);
      q = m.vertices[static_cast<std::size_t>(t[0])] * (1 - s) + m.vertices[static_cast<std::size_t>(t[1])] * s;
    }
    q.x() = lo.x() - 0.1 + (hi.x() - lo.x() + 0.2) * u(rng);
    out.push_back(q);
  }
  return out;
}

}  // namespace

TEST(PointInMesh, UnitCubeRaysThroughFaceDiagonalsAndEdges) {
  const TriangleMesh cube = subdividedBox({0, 0, 0}, {1, 1, 1}, 1);
  PointInMesh pim(cube, "cube");
  // (y, ψ) on a face diagonal of the x-faces: the ray crosses each x-face through the edge
  // shared by its two triangles and must count it once.
  for (double yz : {0.25, 0.5, 0.75}) {
    for (double x : {-0.5, -1e-12, 1e-12, 0.3, 0.5, 0.999999, 1.0 + 1e-12, 2.0}) {
      const bool inside = x > 0.0 && x < 1.0;
      EXPECT_EQ(pim.contains({x, yz, yz}), inside) << x << " " << yz;
      EXPECT_EQ(pim.contains({x, yz, 1.0 - yz}), inside) << x << " " << yz;
    }
  }
  EXPECT_TRUE(pim.contains({0.5, 0.5, 0.5}));
  EXPECT_FALSE(pim.contains({1.5, 0.5, 0.5}));
  EXPECT_FALSE(pim.contains({0.5, 1.5, 0.5}));
  EXPECT_FALSE(pim.contains({0.5, 0.5, -0.5}));
  // Rays along the cube's own edges and faces (y or ψ ∈ {0, 1}) start outside: x < 0 or x > 1.
  for (double y : {0.0, 1.0}) {
    for (double z : {0.0, 0.3, 1.0}) {
      EXPECT_FALSE(pim.contains({-1.0, y, z}));
      EXPECT_FALSE(pim.contains({-1.0, z, y}));
      EXPECT_FALSE(pim.contains({2.0, y, z}));
    }
  }
}

TEST(PointInMesh, SubdividedCubeRaysThroughSharedVertices) {
  // Interior face vertices are shared by 4 or 8 triangles; rays through them exactly.
  const TriangleMesh box = subdividedBox({0, 0, 0}, {1, 1, 1}, 4);
  ASSERT_NO_THROW(ezlift::meshes::validateClosedMesh(box, "box"));
  PointInMesh pim(box, "box");
  for (int j = 1; j < 4; ++j) {
    for (int l = 1; l < 4; ++l) {
      const double y = j / 4.0, z = l / 4.0;
      for (double x : {-0.25, 0.0625, 0.25, 0.5, 0.75, 0.9375, 1.25}) {
        EXPECT_EQ(pim.contains({x, y, z}), x > 0.0 && x < 1.0) << x << " " << y << " " << z;
      }
      // Half-way between grid lines: rays through face-diagonal edges.
      EXPECT_TRUE(pim.contains({0.5, y - 0.125, z - 0.125}));
      EXPECT_TRUE(pim.contains({0.5, y + 0.125, z - 0.125}));
    }
  }
  compareWithOracle(box, randomPoints(box, 3000, 1, 0.3), "box random");
  compareWithOracle(box, degeneratePoints(box, 3000, 2), "box degenerate");
}

TEST(PointInMesh, OctahedronRaysThroughVerticesAndEdges) {
  const TriangleMesh oct = octahedron();
  ASSERT_NO_THROW(ezlift::meshes::validateClosedMesh(oct, "octahedron"));
  PointInMesh pim(oct, "octahedron");
  // Along the x axis the ray passes through the vertices (±1, 0, 0), each shared by 4 faces.
  EXPECT_TRUE(pim.contains({0.0, 0.0, 0.0}));
  EXPECT_TRUE(pim.contains({-0.999, 0.0, 0.0}));
  EXPECT_TRUE(pim.contains({0.999, 0.0, 0.0}));
  EXPECT_FALSE(pim.contains({-2.0, 0.0, 0.0}));
  EXPECT_FALSE(pim.contains({1.5, 0.0, 0.0}));
  // In the planes y = 0 or ψ = 0 the ray crosses edges shared by two faces.
  for (double s : {0.25, -0.25, 0.5, -0.5, 0.75}) {
    const double half = 1.0 - std::abs(s);
    for (double x : {-half - 0.1, -half * 0.5, 0.0, half * 0.5, half + 0.1}) {
      const bool inside = std::abs(x) < half;
      EXPECT_EQ(pim.contains({x, s, 0.0}), inside) << x << " " << s;
      EXPECT_EQ(pim.contains({x, 0.0, s}), inside) << x << " " << s;
    }
  }
  // Rays through the vertices (0, ±1, 0) and (0, 0, ±1) touch the solid at one point only.
  EXPECT_FALSE(pim.contains({-2.0, 1.0, 0.0}));
  EXPECT_FALSE(pim.contains({-2.0, 0.0, -1.0}));
  compareWithOracle(oct, randomPoints(oct, 3000, 3, 0.2), "octahedron random");
  compareWithOracle(oct, degeneratePoints(oct, 3000, 4), "octahedron degenerate");
}

TEST(PointInMesh, TetrahedronRaysAlongEdgesAndThroughVertices) {
  const TriangleMesh tet = tetrahedron();
  PointInMesh pim(tet, "tetrahedron");
  EXPECT_FALSE(pim.contains({-1.0, 0.0, 0.0}));  // the ray runs along the edge (0,0,0)–(1,0,0)
  EXPECT_FALSE(pim.contains({-1.0, 1.0, 0.0}));  // through the vertex (0, 1, 0) only
  EXPECT_FALSE(pim.contains({-1.0, 0.0, 1.0}));
  EXPECT_FALSE(pim.contains({-1.0, 0.5, 0.5}));  // through the edge (0,1,0)–(0,0,1) only
  EXPECT_FALSE(pim.contains({-1.0, 0.2, 0.2}));
  EXPECT_TRUE(pim.contains({0.1, 0.2, 0.2}));
  EXPECT_TRUE(pim.contains({0.05, 0.45, 0.45}));
  EXPECT_FALSE(pim.contains({0.2, 0.45, 0.45}));
  compareWithOracle(tet, randomPoints(tet, 3000, 5, 0.2), "tetrahedron random");
  compareWithOracle(tet, degeneratePoints(tet, 3000, 6), "tetrahedron degenerate");
}

TEST(PointInMesh, ExactNearTheSurfaceAndWithSubnormalCoordinates) {
  // The predicates are exact, so points a subnormal distance from a face are still classified
  // correctly (the tetrahedron is x, y, ψ ≥ 0, x + y + ψ ≤ 1).
  PointInMesh pim(tetrahedron());
  const double tiny = 1e-310;  // subnormal
  EXPECT_TRUE(pim.contains({tiny, tiny, tiny}));
  EXPECT_TRUE(pim.contains({tiny, 0.2, 0.2}));
  EXPECT_FALSE(pim.contains({-tiny, 0.2, 0.2}));
  EXPECT_TRUE(pim.contains({0.2, tiny, 0.2}));
  EXPECT_FALSE(pim.contains({0.2, -tiny, 0.2}));
  EXPECT_TRUE(pim.contains({0.2, 0.2, tiny}));
  EXPECT_FALSE(pim.contains({0.2, 0.2, -tiny}));
  // Next to the slanted face x + y + ψ = 1 (0.25 + 0.25 + 0.5 is exact).
  EXPECT_TRUE(pim.contains({std::nextafter(0.25, 0.0), 0.25, 0.5}));
  EXPECT_FALSE(pim.contains({std::nextafter(0.25, 1.0), 0.25, 0.5}));
  // Coordinates beyond 2^200 are refused (exact products would overflow).
  TriangleMesh huge = tetrahedron();
  for (auto& v : huge.vertices) v *= 0x1p210;
  EXPECT_THROW(PointInMesh(huge, "huge"), MeshError);
}

TEST(PointInMesh, NonConvexTorus) {
  const TriangleMesh t = torus(1.0, 0.4, 24, 12);
  ASSERT_NO_THROW(ezlift::meshes::validateClosedMesh(t, "torus"));
  PointInMesh pim(t, "torus");
  EXPECT_FALSE(pim.contains({0.0, 0.0, 0.0}));  // the hole
  EXPECT_TRUE(pim.contains({1.0, 0.0, 0.0}));
  EXPECT_TRUE(pim.contains({-1.0, 0.0, 0.0}));
  EXPECT_TRUE(pim.contains({0.0, 1.0, 0.0}));
  EXPECT_TRUE(pim.contains({0.0, -1.0, 0.0}));  // the ray crosses the tube twice more ahead
  compareWithOracle(t, randomPoints(t, ezlift::test::caseCount(4000), 7, 0.2), "torus random");
  compareWithOracle(t, degeneratePoints(t, ezlift::test::caseCount(4000), 8), "torus degenerate");
}

TEST(PointInMesh, ZoneMeshAgainstWindingNumber) {
  const auto zone = ezlift::geometry::EngagementZone::cardioid({0.5, 0.4}, 0.15);
  const auto zm = ezlift::meshes::meshZone(zone, {1e-2});  // small mesh: the oracle is O(n) per point
  const int a = compareWithOracle(zm.mesh, randomPoints(zm.mesh, 1500, 9, 0.02), "zone random");
  const int b = compareWithOracle(zm.mesh, degeneratePoints(zm.mesh, 1500, 10), "zone degenerate");
  EXPECT_GT(a, 1400);
  EXPECT_GT(b, 1000);
  // Queries exactly on ring planes (ψ = 0 and ψ = 2π are ring planes of every zone mesh).
  std::vector<Eigen::Vector3d> ring;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.17, 0.17);
  for (int i = 0; i < 1000; ++i) ring.emplace_back(0.5 + u(rng), 0.4 + u(rng), i % 2 ? 0.0 : kTwoPi);
  compareWithOracle(zm.mesh, ring, "zone ring planes");
}

TEST(PointInMesh, RejectsOpenMeshesAndAnswersFalseForNonFinitePoints) {
  TriangleMesh open = tetrahedron();
  open.triangles.pop_back();
  EXPECT_THROW(PointInMesh(open, "open"), MeshError);
  PointInMesh pim(tetrahedron());
  EXPECT_FALSE(pim.contains({std::nan(""), 0.1, 0.1}));
  EXPECT_FALSE(pim.contains({0.1, HUGE_VAL, 0.1}));
  EXPECT_FALSE(pim.contains({-HUGE_VAL, 0.1, 0.1}));
  // Movable.
  PointInMesh moved = std::move(pim);
  EXPECT_TRUE(moved.contains({0.1, 0.2, 0.2}));
  PointInMesh other(octahedron());
  other = std::move(moved);
  EXPECT_TRUE(other.contains({0.1, 0.2, 0.2}));
  EXPECT_FALSE(other.contains({0.1, 0.6, 0.6}));
}

TEST(PointInMesh, FastAndThreadSafeOnAZoneMesh) {
  const auto zone = ezlift::geometry::EngagementZone::cardioid({0.5, 0.4}, 0.15);
  const auto zm = ezlift::meshes::meshZone(zone, {5.5e-4});  // about 10k triangles
  EXPECT_GT(zm.mesh.triangles.size(), 9000u);
  PointInMesh pim(zm.mesh, "zone");
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-0.16, 0.16), h(0.0, kTwoPi);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 200000; ++i) pts.emplace_back(0.5 + u(rng), 0.4 + u(rng), h(rng));
  std::vector<char> expected(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) expected[i] = pim.contains(pts[i]);

  double best = HUGE_VAL;
  long inside = 0;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    long c = 0;
    for (const auto& p : pts) c += pim.contains(p);
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / pts.size();
    best = std::min(best, ns);
    inside = c;
  }
  std::printf("[PointInMesh] %zu triangles: %.1f ns/query (best of 5 over %zu queries, %.1f%% inside)\n",
              zm.mesh.triangles.size(), best, pts.size(), 100.0 * inside / pts.size());
#ifdef NDEBUG
#ifndef EZLIFT_SANITIZED
  EXPECT_LT(best, 1000.0);  // target ≈ 150 ns; generous for a loaded shared machine
#endif
#endif

  std::atomic<long> wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = static_cast<std::size_t>(t); i < pts.size(); i += 2) {
        if (static_cast<char>(pim.contains(pts[i])) != expected[i]) ++wrong;
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(wrong.load(), 0);
}
