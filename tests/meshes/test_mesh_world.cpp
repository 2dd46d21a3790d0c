// The mesh world checked against its exact shape: the analytic checker is the oracle.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/cardioid_range.h"
#include "ezlift/meshes/checker_factory.h"
#include "ezlift/meshes/mesh_world.h"
#include "ezlift/io/input_error.h"
#include "ezlift/meshes/zone_meshes.h"
#include "test_case_count.h"

using namespace ezlift;
using namespace ezlift::geometry;
using ezlift::meshes::MeshWorld;
using ezlift::meshes::MeshWorldOptions;

namespace {

// ρ + margin: the analytic solid grown by the largest amount a conservative mesh query may add.
class InflatedRange final : public RangeModel {
 public:
  InflatedRange(std::shared_ptr<const RangeModel> base, double margin) : base_(std::move(base)), m_(margin) {}
  double range(double a) const override { return base_->range(a) + m_; }
  double rangeDerivative(double a) const override { return base_->rangeDerivative(a); }
  double maxRange() const override { return base_->maxRange() + m_; }
  double minRange() const override { return base_->minRange() + m_; }
  double slopeBound() const override { return base_->slopeBound(); }
  double curvatureBound() const override { return base_->curvatureBound(); }
  std::string name() const override { return "inflated"; }

 private:
  std::shared_ptr<const RangeModel> base_;
  double m_;
};

std::vector<EngagementZone> inflate(const std::vector<EngagementZone>& zones, double margin) {
  std::vector<EngagementZone> out;
  for (const auto& z : zones) out.emplace_back(z.center(), std::make_shared<InflatedRange>(z.rangePtr(), margin));
  return out;
}

std::vector<EngagementZone> testZones() {
  return {EngagementZone::cardioid({0.3, 0.4}, 0.15), EngagementZone::cardioid({0.5, 0.5}, 0.15),
          EngagementZone::cardioid({0.62, 0.45}, 0.15, 0.03), EngagementZone::cardioid({0.8, 0.75}, 0.2)};
}

LiftedState randomStateNear(std::mt19937_64& rng, const std::vector<EngagementZone>& zones) {
  std::uniform_int_distribution<int> pick(0, static_cast<int>(zones.size()) - 1);
  std::uniform_real_distribution<double> u(-0.22, 0.22), h(-0.2, kTwoPi + 0.2);
  const auto& z = zones[pick(rng)];
  return {std::clamp(z.center().x() + u(rng), 0.0, 1.0), std::clamp(z.center().y() + u(rng), 0.0, 1.0), h(rng)};
}

}  // namespace

TEST(MeshWorld, StatesAgreeWithAnalyticWithinTheErrorBand) {
  const auto zones = testZones();
  const Domain domain;
  MeshWorldOptions opt;
  const MeshWorld world(zones, domain, opt);
  const AnalyticChecker exact(zones, domain);
  const AnalyticChecker band(inflate(zones, opt.max_error + 1e-12), domain);
  std::mt19937_64 rng(1);
  int both_hit = 0, mesh_only = 0;
  for (int i = 0; i < 100000; ++i) {
    const LiftedState s = randomStateNear(rng, zones);
    const bool analytic_hit = !exact.checkState(s).free;
    const bool mesh_hit = !world.checkState(s).free;
    ASSERT_FALSE(analytic_hit && !mesh_hit) << "mesh missed a state inside a zone: " << s.x << " " << s.y << " " << s.psi;
    if (mesh_hit && !analytic_hit) {
      ++mesh_only;
      ASSERT_FALSE(band.checkState(s).free) << "mesh-only hit outside the error band";
    }
    both_hit += analytic_hit && mesh_hit;
  }
  EXPECT_GT(both_hit, 10000);
  EXPECT_LT(mesh_only, 2000);
}

TEST(MeshWorld, PiecesAgreeWithAnalyticWithinTheErrorBand) {
  const auto zones = testZones();
  const Domain domain;
  MeshWorldOptions opt;
  const MeshWorld world(zones, domain, opt);
  const AnalyticChecker exact(zones, domain);
  // The chord lies within c of the helix and its capsule reaches c further: mesh points up to 2c
  // away in (x, y) and ψ, where the solid is rotated by up to 2c: radial growth
  // ≤ 2c·(1 + slope + r_max), slope ≤ 0.1 and r_max ≤ 0.2 for these zones.
  const double c = std::max(opt.helix_chord_error, opt.min_capsule_radius);
  const AnalyticChecker band(inflate(zones, opt.max_error + 2.0 * c * (1.0 + 0.1 + 0.2) + 1e-9), domain);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> len(0.0, 0.3);
  std::uniform_int_distribution<int> turn(0, 2);
  int both_hit = 0, both_free = 0;
  for (int i = 0; i < ezlift::test::caseCount(100000); ++i) {
    const MotionPiece p{randomStateNear(rng, zones), static_cast<Turn>(turn(rng)), len(rng), 0.1};
    const CollisionResult a = exact.checkPiece(p), m = world.checkPiece(p);
    // The verdict-only queries (what OMPL's checkMotion asks) agree with the full ones.
    ASSERT_EQ(world.isPieceFree(p), m.free) << "case " << i;
    ASSERT_EQ(exact.isPieceFree(p), a.free) << "case " << i;
    ASSERT_FALSE(!a.free && m.free) << "mesh missed a piece: " << p.start.x << " " << p.start.y << " "
                                    << p.start.psi << " " << turnLetter(p.turn) << " " << p.length;
    if (!m.free && a.free) {
      ASSERT_FALSE(band.checkPiece(p).free) << "mesh-only hit outside the band";
    }
    both_hit += !a.free && !m.free;
    both_free += a.free && m.free;
  }
  EXPECT_GT(both_hit, ezlift::test::caseCount(10000));
  EXPECT_GT(both_free, ezlift::test::caseCount(10000));
}

TEST(MeshWorld, SeamCrossingHelixIsAnsweredOnBothSides) {
  const auto zones = testZones();
  const MeshWorld world(zones, Domain{});
  const AnalyticChecker exact(zones, Domain{});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> off(0.0, 0.3);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    LiftedState s = randomStateNear(rng, zones);
    const bool left = i % 2;
    s.psi = left ? kTwoPi - off(rng) : off(rng);  // heading towards the seam
    const MotionPiece p{s, left ? Turn::Left : Turn::Right, 0.1, 0.1};  // turns 1 rad: crosses ψ = 0 ≡ 2π
    const bool a = !exact.checkPiece(p).free, m = !world.checkPiece(p).free;
    ASSERT_FALSE(a && !m);
    hits += a;
    // Unwrapped start heading gives the same answer.
    MotionPiece shifted = p;
    shifted.start.psi += left ? -kTwoPi : kTwoPi;
    ASSERT_EQ(m, !world.checkPiece(shifted).free);
  }
  EXPECT_GT(hits, 1000);
}

TEST(MeshWorld, ConcurrentQueriesEqualSingleThreaded) {
  const auto zones = testZones();
  const MeshWorld world(zones, Domain{});
  std::mt19937_64 rng(4);
  std::vector<MotionPiece> pieces;
  for (int i = 0; i < 4000; ++i) pieces.push_back({randomStateNear(rng, zones), static_cast<Turn>(i % 3), 0.2, 0.1});
  std::vector<char> expected;
  for (const auto& p : pieces) expected.push_back(world.checkPiece(p).free ? 1 : 0);
  std::atomic<int> mismatches{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int k = 0; k < 3; ++k) {
        for (std::size_t i = t; i < pieces.size(); i += 1) {
          if ((world.checkPiece(pieces[i]).free ? 1 : 0) != expected[i]) ++mismatches;
          if ((world.checkState(pieces[i].start).free) == (world.obstacleContaining(pieces[i].start) >= 0 &&
                                                            Domain{}.contains(pieces[i].start.x, pieces[i].start.y))) {
            ++mismatches;
          }
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(mismatches.load(), 0);
}

TEST(MeshWorld, ExternalObstacleAndBadInput) {
  MeshWorld world({}, Domain{});
  // A box obstacle (x, y) ∈ [0.4, 0.6]², ψ ∈ [1, 2].
  meshes::TriangleMesh box;
  for (int i = 0; i < 8; ++i) box.vertices.emplace_back(i & 1 ? 0.6 : 0.4, i & 2 ? 0.6 : 0.4, i & 4 ? 2.0 : 1.0);
  box.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  world.addObstacle("box", box);
  EXPECT_EQ(world.obstacleCount(), 1u);
  EXPECT_EQ(world.obstacleContaining({0.5, 0.5, 1.5}), 0);
  EXPECT_EQ(world.obstacleContaining({0.5, 0.5, 1.5 + kTwoPi}), 0);  // periodic heading
  EXPECT_EQ(world.obstacleContaining({0.5, 0.5, 2.5}), -1);
  EXPECT_TRUE(world.checkPiece({{0.1, 0.5, 0.0}, Turn::Straight, 0.8, 0.1}).free);
  EXPECT_FALSE(world.checkPiece({{0.1, 0.5, 1.5}, Turn::Straight, 0.8, 0.1}).free);
  // A piece that stays inside the box without touching its surface is still a hit.
  EXPECT_FALSE(world.checkPiece({{0.45, 0.5, 1.5}, Turn::Straight, 0.1, 0.1}).free);
  // Open mesh: rejected, naming it.
  meshes::TriangleMesh open = box;
  open.triangles.pop_back();
  try {
    world.addObstacle("lid-less", open);
    FAIL() << "open mesh accepted";
  } catch (const meshes::MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("lid-less"), std::string::npos);
  }
  EXPECT_THROW(MeshWorld({}, Domain{}, MeshWorldOptions{-1.0}), std::invalid_argument);
  EXPECT_EQ(world.checkState({NAN, 0, 0}).reason, CollisionResult::Reason::kInvalidInput);
}

// Zones with the same range function share one mesh placed by translation (issue 19): far from
// the origin (where the translation rounds) and mixed with other shapes, the instanced world is
// still conservative and within the error band, and exports one translated copy per zone.
TEST(MeshWorld, SharedShapesFarFromTheOriginStayConservative) {
  const Eigen::Vector2d origin(3.0e4, -7.0e3);
  std::vector<EngagementZone> zones;
  const auto shared = std::make_shared<const CardioidRange>(0.15, 0.0);  // one object, many zones
  for (const auto& z : testZones()) zones.emplace_back(z.center() + origin, z.rangePtr());
  zones.emplace_back(Eigen::Vector2d(0.35, 0.75) + origin, shared);
  zones.emplace_back(Eigen::Vector2d(0.7, 0.2) + origin, shared);
  zones.push_back(EngagementZone::cardioid(Eigen::Vector2d(0.2, 0.15) + origin, 0.2));  // equal parameters
  const Domain domain{origin.x(), origin.x() + 1.0, origin.y(), origin.y() + 1.0};
  MeshWorldOptions opt;
  const MeshWorld world(zones, domain, opt);
  // Shapes: cardioid (0.15, 0), (0.15, 0.03), (0.2, 0).
  EXPECT_EQ(world.shapeCount(), 3u);
  EXPECT_EQ(world.obstacleCount(), zones.size());
  const auto exported = ezlift::meshes::meshZones(zones, {opt.max_error});
  ASSERT_EQ(exported.size(), zones.size());
  for (std::size_t i = 0; i < zones.size(); ++i) {
    const ezlift::meshes::TriangleMesh m = world.obstacleMesh(i);
    EXPECT_EQ(m.vertices, exported[i].mesh.vertices) << i;
    EXPECT_EQ(m.triangles, exported[i].mesh.triangles) << i;
    EXPECT_NO_THROW(ezlift::meshes::validateClosedMesh(m, "copy"));
  }

  const AnalyticChecker exact(zones, domain);
  const AnalyticChecker band(inflate(zones, opt.max_error + 1e-9), domain);
  const double c = std::max(opt.helix_chord_error, opt.min_capsule_radius);
  const AnalyticChecker piece_band(inflate(zones, opt.max_error + 2.0 * c * (1.0 + 0.1 + 0.2) + 1e-9), domain);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(zones.size()) - 1), turn(0, 2);
  std::uniform_real_distribution<double> u(-0.22, 0.22), h(-0.2, kTwoPi + 0.2), len(0.0, 0.3);
  const auto near = [&]() {
    const auto& z = zones[pick(rng)];
    return LiftedState{z.center().x() + u(rng), z.center().y() + u(rng), h(rng)};
  };
  int state_hits = 0, piece_hits = 0;
  for (int i = 0; i < 30000; ++i) {
    const LiftedState s = near();
    const bool a = !exact.checkState(s).free, m = !world.checkState(s).free;
    ASSERT_FALSE(a && !m) << "mesh missed a state inside a zone: " << s.x << " " << s.y << " " << s.psi;
    if (m && !a) {
      ASSERT_FALSE(band.checkState(s).free) << "mesh-only hit outside the error band";
    }
    state_hits += a;
    const MotionPiece p{near(), static_cast<Turn>(turn(rng)), len(rng), 0.1};
    const CollisionResult pa = exact.checkPiece(p), pm = world.checkPiece(p);
    ASSERT_FALSE(!pa.free && pm.free) << "mesh missed a piece: " << p.start.x << " " << p.start.y << " "
                                      << p.start.psi << " " << turnLetter(p.turn) << " " << p.length;
    if (!pm.free && pa.free) {
      ASSERT_FALSE(piece_band.checkPiece(p).free) << "mesh-only hit outside the band";
    }
    piece_hits += !pa.free;
  }
  EXPECT_GT(state_hits, 3000);
  EXPECT_GT(piece_hits, 3000);
}

// The memory guard of a world counts distinct shapes; an export still writes every zone's copy.
TEST(MeshWorld, SizeGuardCountsDistinctShapes) {
  std::vector<EngagementZone> zones;
  for (int i = 0; i < 4000; ++i) zones.push_back(EngagementZone::cardioid({0.001 * i, 0.0}, 0.15));
  const ezlift::meshes::ZoneMeshOptions opt{1e-3};
  const std::vector<std::size_t> shapes = ezlift::meshes::groupZoneShapes(zones);
  ASSERT_EQ(shapes.size(), zones.size());
  EXPECT_TRUE(std::all_of(shapes.begin(), shapes.end(), [](std::size_t s) { return s == 0; }));
  EXPECT_EQ(ezlift::meshes::estimateMeshWorldTriangles(zones, opt) * zones.size(),
            ezlift::meshes::estimateZoneMeshTriangles(zones, opt));
  EXPECT_NO_THROW(ezlift::meshes::requireMeshableWorld(zones, opt, "s.json"));
  EXPECT_THROW(ezlift::meshes::requireMeshableZones(zones, opt, "s.json"), ezlift::InputError);
  zones.push_back(EngagementZone::cardioid({0.0, 1.0}, 0.15, 0.01));  // a second shape
  EXPECT_EQ(ezlift::meshes::groupZoneShapes(zones).back(), 1u);

  // A few large distinct shapes among many identical small zones: the world holds the large
  // meshes in full (regression: the guard once took the average zone's size times the shape
  // count, passed 20 shapes of r_max 40 plus 2000 tiny zones, and the world ran out of memory).
  std::vector<EngagementZone> large;
  for (int i = 0; i < 20; ++i) large.push_back(EngagementZone::cardioid({5.0 + 4.5 * i, 50.0}, 40.0 - 0.01 * i));
  const std::size_t large_only = ezlift::meshes::estimateMeshWorldTriangles(large, opt);
  ASSERT_GT(large_only, ezlift::meshes::kMaxZoneMeshTriangles);
  std::vector<EngagementZone> mixed = large;
  for (int i = 0; i < 2000; ++i) mixed.push_back(EngagementZone::cardioid({1.0 + 0.045 * i, 99.0}, 0.01));
  const std::vector<EngagementZone> one_tiny(mixed.begin() + 20, mixed.begin() + 21);
  EXPECT_EQ(ezlift::meshes::estimateMeshWorldTriangles(mixed, opt),
            large_only + ezlift::meshes::estimateMeshWorldTriangles(one_tiny, opt));
  EXPECT_THROW(ezlift::meshes::requireMeshableWorld(mixed, opt, "s.json"), ezlift::InputError);
}

// The checker factory: each kind by name, and the world's memory guard before any meshing (the
// error names the caller's file and the field "zones").
TEST(CheckerFactory, BuildsEachKindAndGuardsTheWorld) {
  const Domain domain;
  const std::vector<EngagementZone> zones = {EngagementZone::cardioid({0.5, 0.5}, 0.15)};
  const auto analytic = ezlift::meshes::makeChecker(CheckerKind::kAnalytic, zones, domain, MeshWorldOptions{1e-2}, "s.json");
  EXPECT_EQ(analytic->name(), "analytic");
  EXPECT_NE(dynamic_cast<const AnalyticChecker*>(analytic.get()), nullptr);
  const auto mesh = ezlift::meshes::makeChecker(CheckerKind::kMesh, zones, domain, MeshWorldOptions{1e-2}, "s.json");
  EXPECT_EQ(mesh->name(), "mesh");
  const auto* world = dynamic_cast<const MeshWorld*>(mesh.get());
  ASSERT_NE(world, nullptr);
  EXPECT_EQ(world->options().max_error, 1e-2);
  EXPECT_FALSE(mesh->checkState({0.5, 0.5, 0.0}).free);
  EXPECT_TRUE(mesh->checkState({0.05, 0.05, 0.0}).free);

  std::vector<EngagementZone> distinct;  // 4000 shapes: far beyond kMaxZoneMeshTriangles at 1e-4
  for (int i = 0; i < 4000; ++i) distinct.push_back(EngagementZone::cardioid({0.5, 0.5}, 0.1 + 1e-5 * i));
  ASSERT_GT(ezlift::meshes::estimateMeshWorldTriangles(distinct, {1e-4}), 2 * ezlift::meshes::kMaxZoneMeshTriangles);
  try {
    (void)ezlift::meshes::makeChecker(CheckerKind::kMesh, distinct, domain, MeshWorldOptions{1e-4}, "s.json");
    ADD_FAILURE() << "no InputError";
  } catch (const ezlift::InputError& e) {
    EXPECT_EQ(e.file(), "s.json");
    EXPECT_EQ(e.field(), "zones");
    EXPECT_NE(e.reason().find("distinct shapes"), std::string::npos) << e.what();
  }
  // The analytic checker needs no meshing, so no guard.
  EXPECT_NO_THROW(ezlift::meshes::makeChecker(CheckerKind::kAnalytic, distinct, domain, MeshWorldOptions{1e-4}, "s.json"));
}

TEST(CheckerFactory, ToleranceErrorsNameTheCallersField) {
  const Domain domain;
  const std::vector<EngagementZone> zones = {EngagementZone::cardioid({0.5, 0.5}, 0.15)};
  const double bads[] = {0.0, -1.0, NAN, INFINITY, 1e-300};  // 1e-300: past the ring-size cap
  for (const double bad : bads) {
    try {
      (void)ezlift::meshes::makeChecker(CheckerKind::kMesh, zones, domain, MeshWorldOptions{bad}, "s.json", "--max-error");
      ADD_FAILURE() << bad << ": no InputError";
    } catch (const ezlift::InputError& e) {
      EXPECT_EQ(e.file(), "<argument>") << bad;
      EXPECT_EQ(e.field(), "--max-error") << bad;
    }
  }
  // A tolerance far above the zone's size is the coarsest mesh, still conservative and bounded
  // (its vertices once moved out by max_error/1000, and the triangles' areas overflowed).
  for (const double huge : {1e9, 1e300}) {
    const auto world = ezlift::meshes::makeMeshWorld(zones, domain, MeshWorldOptions{huge}, "s.json");
    EXPECT_FALSE(world->checkState({0.5, 0.5, 0.0}).free) << huge;
    EXPECT_TRUE(world->checkState({0.05, 0.05, 0.0}).free) << huge;
    const ezlift::meshes::ZoneMesh m = ezlift::meshes::meshZone(zones[0], {huge});
    EXPECT_LT(m.radial_offset, 0.15) << huge;
    EXPECT_LE(m.error_bound, huge);
  }
}

TEST(ZoneMeshNames, ZoneMeshesByIndexFindsEachZonesMesh) {
  using ezlift::meshes::NamedMesh;
  using ezlift::meshes::OtherMeshNames;
  using ezlift::meshes::zoneMeshesByIndex;
  const std::vector<EngagementZone> zones = {EngagementZone::cardioid({0.3, 0.3}, 0.15), EngagementZone::cardioid({0.7, 0.7}, 0.1)};
  std::vector<NamedMesh> named = ezlift::meshes::meshZones(zones, {1e-2});
  std::reverse(named.begin(), named.end());  // order does not matter, names do
  named.push_back({"obstacle_0", named[0].mesh});
  const auto of_zone = zoneMeshesByIndex(named, 2, "m.obj", "--mesh", OtherMeshNames::kIgnore);
  ASSERT_EQ(of_zone.size(), 2u);
  EXPECT_EQ(of_zone[0]->name, "ez_0");
  EXPECT_EQ(of_zone[1]->name, "ez_1");
  const auto refused = [&](std::vector<NamedMesh> meshes, std::size_t count, OtherMeshNames others, const std::string& part) {
    try {
      (void)zoneMeshesByIndex(meshes, count, "m.obj", "--mesh", others);
      ADD_FAILURE() << part << ": no InputError";
    } catch (const ezlift::InputError& e) {
      EXPECT_EQ(e.file(), "m.obj");
      EXPECT_EQ(e.field(), "--mesh");
      EXPECT_NE(e.reason().find(part), std::string::npos) << e.what();
    }
  };
  refused(named, 2, OtherMeshNames::kRefuse, "'obstacle_0' is not a zone mesh");
  refused(named, 1, OtherMeshNames::kIgnore, "'ez_1': the scenario has 1 zone");
  refused(named, 3, OtherMeshNames::kIgnore, "no mesh 'ez_2' for zone 2");
  std::vector<NamedMesh> twice = named;
  twice.push_back(named[1]);
  refused(twice, 2, OtherMeshNames::kIgnore, "'" + named[1].name + "' appears twice");
  std::vector<NamedMesh> padded = {{"ez_00", named[0].mesh}, named[1]};  // not zoneMeshName's spelling
  refused(padded, 2, OtherMeshNames::kRefuse, "'ez_00' is not a zone mesh");
}
