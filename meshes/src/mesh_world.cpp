#include "ezlift/meshes/mesh_world.h"

#include "unit_roundoff.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBB.h>

#include "ezlift/geometry/analytic_piece_check.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/meshes/cardioid_mesher.h"
#include "ezlift/meshes/point_in_mesh.h"
#include "ezlift/meshes/zone_meshes.h"
#include "capsule_mesh_query.h"
#include "compact_obb_tree.h"
#include "footprint_grid.h"

namespace ezlift::meshes {

using geometry::CollisionResult;
using geometry::kTwoPi;
using geometry::LiftedState;
using geometry::MotionPiece;
using geometry::Turn;

namespace {

using Bvh = fcl::BVHModel<fcl::OBB<double>>;

// One mesh and everything built over it, shared by every obstacle of the same shape (zones with
// the same range function share one, centred at the origin; an external obstacle has its own,
// in the lifted frame).
struct Shape {
  explicit Shape(PointInMesh locator) : inside(std::move(locator)) {}
  TriangleMesh mesh;  // local frame: obstacle point = mesh point + the obstacle's offset
  std::shared_ptr<Bvh> bvh;
  PointInMesh inside;
  // The BVH's hierarchy one cache line per node (refers to *bvh's triangles): the narrowphase
  // traverses this copy (see compact_obb_tree.h).
  std::shared_ptr<const detail::CompactObbTree> tree;
  double psi_lo = 0.0, psi_hi = kTwoPi;  // ψ extent of the mesh
  bool periodic_zone = false;            // a zone mesh: covers [0, 2π] itself, no shifts needed
  // A vertical bounding cylinder of the mesh (every vertex, hence the mesh, lies within
  // `cylinder_radius` of `cylinder_axis` in the plane): cheaper and tighter than the box for the
  // round zone tubes, it skips most chords and in-solid tests before any BVH work.
  Eigen::Vector2d cylinder_axis = Eigen::Vector2d::Zero();
  double cylinder_radius = 0.0;

  // Might the capsule (segment a–b in the plane, local frame, radius r) reach into the cylinder?
  bool mayTouch(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) const {
    const Eigen::Vector2d p(a.x(), a.y()), d(b.x() - a.x(), b.y() - a.y());
    const double dd = d.squaredNorm();
    const double t = dd > 0.0 ? std::clamp(d.dot(cylinder_axis - p) / dd, 0.0, 1.0) : 0.0;
    const double reach = cylinder_radius + r + 1e-9;  // 1e-9: rounding allowance (LU)
    return (p + t * d - cylinder_axis).squaredNorm() <= reach * reach;
  }
};

// An obstacle: a shape placed by a planar translation (exact zero for external obstacles).
struct Obstacle {
  std::string name;
  std::shared_ptr<const Shape> shape;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // (x_c, y_c, 0)
  detail::PlanarBox box{};                           // world footprint, rounded outwards

  // The local-frame point of world point p: p − offset, each coordinate rounded once, so off by
  // at most u·|p − offset| per coordinate (docs/mesh_error_bound.md, "Shared meshes").
  Eigen::Vector3d local(const Eigen::Vector3d& p) const { return p - offset; }
};

std::shared_ptr<Bvh> buildBvh(const TriangleMesh& mesh, const std::string& name) {
  auto bvh = std::make_shared<Bvh>();
  std::vector<fcl::Triangle> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  const auto check = [&](int status, const char* step) {
    if (status != fcl::BVH_OK) {
      throw MeshError("mesh '" + name + "': FCL BVH " + step + " failed with status " + std::to_string(status));
    }
  };
  check(bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(mesh.vertices.size())), "beginModel");
  check(bvh->addSubModel(mesh.vertices, tris), "addSubModel");
  check(bvh->endModel(), "endModel");
  bvh->computeLocalAABB();
  return bvh;
}

struct Segment {
  Eigen::Vector3d a, b;  // lifted-frame end points, ψ within [0, 2π]
  double radius;         // capsule radius
  double s0;             // arc length at a
};

// Covers a piece by capsules whose union contains it, each within one heading period.
// The capsule cover's constants; capsuleCoverDeviation() states the bound they give.
constexpr double kMaxChordTurn = 0.5;             // rad, largest turning angle of one chord
constexpr double kCapsuleRelativeSlack = 1e-9;    // capsule radius over the chord's sagitta
constexpr double kCapsuleAbsoluteSlack = 1e-12;   // LU, covers the chord ends' rounding
// A point of a helix's cover lies at most this times helix_chord_error from the helix: the
// capsule radius (1) plus the chord's distance from the helix (at most 1.05 sagitta for
// δ ≤ kMaxChordTurn).
constexpr double kCoverDeviationPerChordError = 2.05;

template <typename Emit>
void coverPiece(const MotionPiece& piece, const MeshWorldOptions& opt, Emit&& emit) {
  if (piece.turn == Turn::Straight) {
    const LiftedState e = piece.end();
    const double psi = geometry::wrapToTwoPi(piece.start.psi);
    emit(Segment{{piece.start.x, piece.start.y, psi}, {e.x, e.y, psi}, opt.min_capsule_radius, 0.0});
    return;
  }
  const double radius = piece.turn_radius;
  // Largest turning angle δ per chord with sagitta R(1 − cos(δ/2)) ≤ helix_chord_error.
  const double ratio = std::min(opt.helix_chord_error / radius, 1.0);
  const double delta_max = std::min(2.0 * std::acos(1.0 - ratio), kMaxChordTurn);
  const double sweep = piece.length / radius;
  const int chords = std::max(1, static_cast<int>(std::ceil(sweep / delta_max)));
  const double delta = sweep / chords;
  const double cap = std::max(radius * (1.0 - std::cos(0.5 * delta)) * (1.0 + kCapsuleRelativeSlack) +
                                  kCapsuleAbsoluteSlack,
                              opt.min_capsule_radius);
  // Chord ends on the circle: p(ψ) = centre + R·side·(sin ψ, −cos ψ), side = +1 left, −1 right,
  // with (cos ψ, sin ψ) advanced by a rotation of ±δ per chord instead of a sin/cos per end.
  // After k ≤ 2π/δ_min + 1 rotations the direction is off by a few k ulp, ~1e-14 R: far inside
  // the 1e-12 LU slack of `cap`.
  const double side = (piece.turn == Turn::Left) ? 1.0 : -1.0;
  const Eigen::Vector2d centre = piece.turnCenter();
  const double cd = std::cos(delta), sd = side * std::sin(delta);
  double cu = std::cos(piece.start.psi), su = std::sin(piece.start.psi);
  const double kappa = side / radius;
  LiftedState p1{piece.start.x, piece.start.y, piece.start.psi};
  for (int i = 0; i < chords; ++i) {
    const double s0 = piece.length * i / chords;
    const double s1 = (i + 1 == chords) ? piece.length : piece.length * (i + 1) / chords;
    const LiftedState p0 = p1;
    const double cu1 = cu * cd - su * sd, su1 = su * cd + cu * sd;
    cu = cu1, su = su1;
    p1 = {centre.x() + side * radius * su, centre.y() - side * radius * cu, piece.start.psi + kappa * s1};
    // Shift the chord into the period of its start, split at the seam if it crosses it.
    const double shift = std::floor(p0.psi / kTwoPi) * kTwoPi;
    double psi0 = p0.psi - shift, psi1 = p1.psi - shift;
    if (psi0 >= kTwoPi) psi0 -= kTwoPi, psi1 -= kTwoPi;  // rounding
    const Eigen::Vector3d a(p0.x, p0.y, psi0), b(p1.x, p1.y, psi1);
    const double seam = (psi1 > kTwoPi) ? kTwoPi : (psi1 < 0.0 ? 0.0 : NAN);
    if (std::isnan(seam)) {
      emit(Segment{a, b, cap, s0});
      continue;
    }
    // Linear in ψ along the chord: split where ψ = seam; the second half moves one period.
    const double t = (seam - psi0) / (psi1 - psi0);
    const Eigen::Vector3d m = a + t * (b - a);
    emit(Segment{a, m, cap, s0});
    const double wrap = (seam == kTwoPi) ? -kTwoPi : kTwoPi;
    emit(Segment{m + Eigen::Vector3d(0, 0, wrap), b + Eigen::Vector3d(0, 0, wrap), cap,
                 s0 + t * (s1 - s0)});
  }
}

bool capsuleHitsMesh(const Segment& seg, const detail::CompactObbTree& tree, double psi_shift) {
  const Eigen::Vector3d shift(0, 0, psi_shift);
  return tree.capsuleTouches(seg.a + shift, seg.b + shift, seg.radius);
}

}  // namespace

double capsuleCoverDeviation(const MeshWorldOptions& options) {
  return kCoverDeviationPerChordError * options.helix_chord_error + options.min_capsule_radius +
         kCapsuleAbsoluteSlack;
}

struct MeshWorld::Impl {
  geometry::Domain domain;
  MeshWorldOptions options;
  std::vector<Obstacle> obstacles;
  std::size_t shapes = 0;              // distinct shapes (meshes, BVHs) held
  double max_offset = 0.0;             // largest |offset| coordinate over the obstacles (LU)
  detail::FootprintGrid broadphase;  // planar bounding boxes of the obstacles

  // A fresh broadphase over every obstacle's planar footprint (every zone tube spans the whole
  // heading period, so the footprint is all that separates obstacles).
  void rebuildBroadphase() {
    std::vector<detail::PlanarBox> boxes;
    boxes.reserve(obstacles.size());
    for (const auto& ob : obstacles) boxes.push_back(ob.box);
    broadphase = detail::FootprintGrid(std::move(boxes));
  }
  std::size_t triangles = 0;
  double build_seconds = 0.0;
  bool building = false;  // constructor adding zones: one broadphase build at the end

  // Candidate obstacles whose planar footprints overlap [lo, hi] (ψ ignored), in index order.
  template <typename Visit>
  void candidates(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Visit&& visit) const {
    broadphase.query(lo.x(), lo.y(), hi.x(), hi.y(), visit);
  }

  // ψ shifts (multiples of 2π) under which a shape may contain points with ψ ∈ [0, 2π].
  template <typename Visit>
  static void forShifts(const Shape& o, Visit&& visit) {
    if (o.periodic_zone) {
      visit(0.0);
      return;
    }
    const int m0 = static_cast<int>(std::floor(o.psi_lo / kTwoPi)) - 1;
    const int m1 = static_cast<int>(std::ceil(o.psi_hi / kTwoPi)) + 1;
    for (int m = m0; m <= m1; ++m) {
      // mesh point ψ_mesh = ψ_query + 2πm must be in [psi_lo, psi_hi] for some ψ_query ∈ [0, 2π].
      if (kTwoPi * m + kTwoPi < o.psi_lo || kTwoPi * m > o.psi_hi) continue;
      visit(kTwoPi * m);
    }
  }

  // `p` in the shape's local frame.
  static bool pointInside(const Shape& o, const Eigen::Vector3d& p) {
    bool inside = false;
    forShifts(o, [&](double shift) {
      if (!inside && o.inside.contains(p + Eigen::Vector3d(0, 0, shift))) inside = true;
    });
    return inside;
  }

  // Builds a shape over `mesh` (validated); MeshError naming `name` on failure.
  static std::shared_ptr<const Shape> makeShape(const std::string& name, TriangleMesh mesh, bool periodic_zone) {
    validateClosedMesh(mesh, name);
    auto o = std::make_shared<Shape>(PointInMesh(mesh, name));
    o->bvh = buildBvh(mesh, name);
    o->tree = std::make_shared<const detail::CompactObbTree>(*o->bvh);
    o->periodic_zone = periodic_zone;
    o->psi_lo = o->psi_hi = mesh.vertices.front().z();
    for (const auto& v : mesh.vertices) {
      o->psi_lo = std::min(o->psi_lo, v.z());
      o->psi_hi = std::max(o->psi_hi, v.z());
    }
    Eigen::Vector2d lo(mesh.vertices.front().x(), mesh.vertices.front().y()), hi = lo;
    for (const auto& v : mesh.vertices) {
      lo = lo.cwiseMin(v.head<2>());
      hi = hi.cwiseMax(v.head<2>());
    }
    o->cylinder_axis = 0.5 * (lo + hi);
    for (const auto& v : mesh.vertices) {
      o->cylinder_radius = std::max(o->cylinder_radius, (v.head<2>() - o->cylinder_axis).norm());
    }
    o->cylinder_radius *= 1.0 + 1e-12;  // the norm's rounding
    o->mesh = std::move(mesh);
    return o;
  }

  // Places `shape` at `offset` as the next obstacle.
  void place(const std::string& name, std::shared_ptr<const Shape> shape, const Eigen::Vector2d& offset) {
    Obstacle ob;
    ob.name = name;
    ob.offset = Eigen::Vector3d(offset.x(), offset.y(), 0.0);
    const fcl::AABB<double>& b = shape->bvh->aabb_local;
    // World footprint = local box + offset, grown so that it contains every world point whose
    // rounded local coordinates lie in the local box (|error| ≤ u·|p − offset| ≤ u·|local box|),
    // and the rounding of the sum itself.
    const double mag = std::max({std::abs(b.min_.x()), std::abs(b.min_.y()), std::abs(b.max_.x()),
                                 std::abs(b.max_.y())});
    const double slack = 8.0 * kUnitRoundoff * (mag + std::max(std::abs(offset.x()), std::abs(offset.y()))) +
                         std::numeric_limits<double>::denorm_min();
    ob.box = {b.min_.x() + offset.x() - slack, b.min_.y() + offset.y() - slack, b.max_.x() + offset.x() + slack,
              b.max_.y() + offset.y() + slack};
    max_offset = std::max({max_offset, std::abs(offset.x()), std::abs(offset.y())});
    triangles += shape->mesh.triangles.size();
    ob.shape = std::move(shape);
    obstacles.push_back(std::move(ob));
  }
};

MeshWorld::MeshWorld(const std::vector<geometry::EngagementZone>& zones, const geometry::Domain& domain,
                     const MeshWorldOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (!(options.max_error > 0.0) || !std::isfinite(options.max_error)) {
    throw std::invalid_argument("MeshWorld: max_error must be finite and > 0");
  }
  if (!(options.helix_chord_error > 0.0) || !(options.min_capsule_radius > 0.0) ||
      !std::isfinite(options.helix_chord_error) || !std::isfinite(options.min_capsule_radius)) {
    throw std::invalid_argument("MeshWorld: helix_chord_error and min_capsule_radius must be finite and > 0");
  }
  impl_->domain = domain;
  impl_->options = options;
  const auto t0 = std::chrono::steady_clock::now();
  impl_->obstacles.reserve(zones.size());
  impl_->building = true;
  // One mesh, BVH and point-in-solid locator per distinct shape, centred at the origin, each
  // zone a translated instance of its shape (zone_meshes.h).
  ZoneShapes zone_shapes = meshZoneShapes(zones, ZoneMeshOptions{options.max_error});
  std::vector<std::shared_ptr<const Shape>> shapes(zone_shapes.shapes.size());
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    ZoneMesh& zm = zone_shapes.shapes[s];
    // Named after the first zone that uses the shape.
    const std::size_t first = static_cast<std::size_t>(
        std::find(zone_shapes.shape_of_zone.begin(), zone_shapes.shape_of_zone.end(), s) -
        zone_shapes.shape_of_zone.begin());
    const std::string name = zoneMeshName(first);
    if (!(zm.psi_min < 0.0 && zm.psi_max > kTwoPi)) {
      throw MeshError("mesh '" + name + "': does not cover the heading range [0, 2π] strictly");
    }
    shapes[s] = Impl::makeShape(name, std::move(zm.mesh), true);
  }
  impl_->shapes = shapes.size();
  for (std::size_t i = 0; i < zones.size(); ++i) {
    impl_->place(zoneMeshName(i), shapes[zone_shapes.shape_of_zone[i]], zones[i].center());
  }
  impl_->building = false;
  impl_->rebuildBroadphase();
  impl_->build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Self-test of the narrowphase over an FCL-built BVH: a capsule crossing a mesh surface must
  // be reported, one far away must not (guards against a BVH layout this code misreads).
  {
    TriangleMesh tet{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
    const auto bvh = buildBvh(tet, "self-test");
    // The compact copy one node per FCL node (reading FCL's layout all the way down) and at the
    // world's leaf size (here one leaf of all four triangles).
    const detail::CompactObbTree per_node(*bvh, 1), tree(*bvh);
    const Segment through{{0.2, 0.2, -0.5}, {0.2, 0.2, 0.5}, options.min_capsule_radius, 0.0};
    const Segment away{{2.0, 2.0, -0.5}, {2.0, 2.0, 0.5}, options.min_capsule_radius, 0.0};
    if (!detail::capsuleTouchesMesh(*bvh, through.a, through.b, through.radius) ||
        detail::capsuleTouchesMesh(*bvh, away.a, away.b, away.radius) || !capsuleHitsMesh(through, tree, 0.0) ||
        capsuleHitsMesh(away, tree, 0.0) || !capsuleHitsMesh(through, per_node, 0.0) ||
        capsuleHitsMesh(away, per_node, 0.0)) {
      throw MeshError("mesh world self-test failed: capsule query over FCL's BVHModel<OBB> misreports a known case");
    }
  }
}

MeshWorld::~MeshWorld() = default;

void MeshWorld::addObstacle(const std::string& name, const TriangleMesh& mesh) {
  impl_->place(name, Impl::makeShape(name, mesh, false), Eigen::Vector2d::Zero());
  ++impl_->shapes;
  if (!impl_->building) impl_->rebuildBroadphase();
}

std::size_t MeshWorld::obstacleCount() const { return impl_->obstacles.size(); }
const std::string& MeshWorld::obstacleName(std::size_t i) const { return impl_->obstacles.at(i).name; }
TriangleMesh MeshWorld::obstacleMesh(std::size_t i) const {
  const Obstacle& o = impl_->obstacles.at(i);
  return translatedMesh(o.shape->mesh, o.offset.head<2>());
}
std::size_t MeshWorld::triangleCount() const { return impl_->triangles; }
std::size_t MeshWorld::shapeCount() const { return impl_->shapes; }
double MeshWorld::buildSeconds() const { return impl_->build_seconds; }
const geometry::Domain& MeshWorld::domain() const { return impl_->domain; }
const MeshWorldOptions& MeshWorld::options() const { return impl_->options; }

int MeshWorld::obstacleContaining(const LiftedState& state) const {
  if (!geometry::isFinite(state)) return -1;
  const Eigen::Vector3d p(state.x, state.y, geometry::wrapToTwoPi(state.psi));
  int hit = -1;
  impl_->candidates(p, p, [&](int i) {
    const Obstacle& o = impl_->obstacles[i];
    const Eigen::Vector3d q = o.local(p);
    if (o.shape->mayTouch(q, q, 0.0) && Impl::pointInside(*o.shape, q)) {
      hit = i;
      return false;
    }
    return true;
  });
  return hit;
}

CollisionResult MeshWorld::checkState(const LiftedState& state) const {
  if (!geometry::isFinite(state)) return CollisionResult::invalidInput();
  if (!impl_->domain.contains(state.x, state.y)) return CollisionResult::domainExit(0.0);
  const int i = obstacleContaining(state);
  return i >= 0 ? CollisionResult::zoneHit(i, 0.0) : CollisionResult::clear();
}

CollisionResult MeshWorld::checkPiece(const MotionPiece& piece) const { return pieceQuery(piece, false); }

bool MeshWorld::isPieceFree(const MotionPiece& piece) const { return pieceQuery(piece, true).free; }

CollisionResult MeshWorld::pieceQuery(const MotionPiece& piece, bool verdict_only) const {
  if (!geometry::isFinite(piece.start) || !std::isfinite(piece.length) || piece.length < 0.0 ||
      (piece.turn != Turn::Straight && !(piece.turn_radius > 0.0 && std::isfinite(piece.turn_radius)))) {
    return CollisionResult::invalidInput();
  }
  CollisionResult result = CollisionResult::clear();
  const double exit_s = geometry::firstDomainExitArcLength(piece, impl_->domain);
  if (exit_s >= 0.0) result = CollisionResult::domainExit(exit_s);
  if (verdict_only && !result.free) return result;

  thread_local std::vector<Segment> segments;
  segments.clear();
  coverPiece(piece, impl_->options, [](const Segment& s) { segments.push_back(s); });
  const std::vector<Segment>& cover = segments;
  Eigen::Vector3d lo = cover.front().a, hi = lo;
  double pad = 0.0;
  for (const auto& s : cover) {
    lo = lo.cwiseMin(s.a).cwiseMin(s.b);
    hi = hi.cwiseMax(s.a).cwiseMax(s.b);
    pad = std::max(pad, s.radius);
  }
  // Each capsule is tested in an obstacle's local frame with its radius grown by the rounding
  // of the translation (see below); pad the broadphase box by the largest such growth too.
  const double coord = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
  pad += 8.0 * kUnitRoundoff * (coord + impl_->max_offset);
  lo -= Eigen::Vector3d::Constant(pad);
  hi += Eigen::Vector3d::Constant(pad);

  impl_->candidates(lo, hi, [&](int i) {
    const Obstacle& o = impl_->obstacles[i];
    const Shape& shape = *o.shape;
    for (std::size_t k = 0; k < cover.size(); ++k) {
      const Segment& world_seg = cover[k];
      if (!result.free && world_seg.s0 >= result.arc_length) break;  // cannot be earlier
      // The capsule in the shape's frame: each end point is off by at most u·|end − offset| per
      // coordinate, so growing the radius by 2u·(|a'|∞ + |b'|∞) (≥ √3 times that error, with
      // slack for its own rounding) keeps the exact translated capsule inside it.
      Segment seg{o.local(world_seg.a), o.local(world_seg.b), world_seg.radius, world_seg.s0};
      seg.radius += 2.0 * kUnitRoundoff * (seg.a.cwiseAbs().maxCoeff() + seg.b.cwiseAbs().maxCoeff());
      // The cover is a polyline, broken only where it is moved by a period at the seam. Where
      // no capsule touches the surface, each connected run stays on the side of its first
      // point, so that point's in-solid test decides the run.
      // (Equal world points have equal local points, so runs stay connected in the local frame.)
      const bool run_start = (k == 0) || cover[k - 1].b != world_seg.a;
      if (!shape.mayTouch(seg.a, seg.b, seg.radius)) continue;  // neither touches nor starts inside
      bool hit = run_start && Impl::pointInside(shape, seg.a);
      if (!hit) {
        Impl::forShifts(shape, [&](double shift) {
          if (!hit && capsuleHitsMesh(seg, *shape.tree, shift)) hit = true;
        });
      }
      if (hit) {
        if (result.free || seg.s0 < result.arc_length ||
            (seg.s0 == result.arc_length && result.reason == CollisionResult::Reason::kZone && i < result.zone)) {
          result = CollisionResult::zoneHit(i, seg.s0);
        }
        break;
      }
    }
    return !(verdict_only && !result.free);  // the verdict is known at the first hit
  });
  return result;
}

}  // namespace ezlift::meshes
