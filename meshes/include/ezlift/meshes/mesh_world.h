#pragma once
/// \file mesh_world.h
/// The mesh collision world: every obstacle as a triangle mesh in an FCL bounding-volume
/// hierarchy (BVHModel<OBB>) behind a grid broadphase over the planar footprints, with
/// point-in-solid and conservative swept-piece queries (how and why: docs/design_notes.md,
/// "mesh_world.h").

#include <memory>
#include <string>
#include <vector>

#include "ezlift/geometry/checker_kind.h"
#include "ezlift/geometry/collision_checker.h"
#include "ezlift/geometry/collision_result.h"
#include "ezlift/geometry/domain.h"
#include "ezlift/geometry/engagement_zone.h"
#include "ezlift/geometry/lifted_state.h"
#include "ezlift/geometry/motion_piece.h"
#include "ezlift/meshes/triangle_mesh.h"

namespace ezlift::meshes {

/// Options of the mesh world.
struct MeshWorldOptions {
  /// Mesher tolerance (LU): each zone mesh contains its solid and lies within this of it on
  /// every heading plane (see cardioid_mesher.h).
  double max_error = 1e-3;
  /// Radius (LU) of the capsule swept along a helix chord. A helix of radius R is covered by
  /// chords of turning angle δ with R(1 − cos(δ/2)) ≤ this, so the helix lies inside the union
  /// of the capsules: the query is conservative. Also the ceiling on false hits near a surface
  /// (on top of max_error). Smaller values cost more chords per helix.
  double helix_chord_error = 2.5e-4;
  /// Capsule radius (LU) for straight pieces (a zero radius is not robust in FCL's GJK).
  double min_capsule_radius = 1e-6;
};

/// How far (lifted frame, x and y in LU, ψ in rad) any point of the capsule cover that the mesh
/// world sweeps along a motion piece may lie from the piece itself, for these options:
/// 2.05·helix_chord_error + min_capsule_radius + 10⁻¹² (derivation: docs/design_notes.md,
/// "mesh_world.h"). It is what the mesh world adds on top of max_error along a piece (compare's
/// clearance bound uses it). Precondition: options as MeshWorld accepts them. Pure, thread-safe.
double capsuleCoverDeviation(const MeshWorldOptions& options);

/// The mesh collision checker. Thread-safety: all queries are const and safe to call
/// concurrently on a shared world (each uses its own FCL request/result objects; no query-time
/// statistics are kept).
///
/// Frames: the lifted frame (x LU, y LU, ψ rad). Zone meshes cover ψ beyond [0, 2π] on both
/// sides; queries are wrapped into [0, 2π) (pieces are split at the seam ψ = 0 ≡ 2π), so a
/// query across the seam is answered on both sides. External obstacles are treated as periodic
/// in ψ too: a state is inside if any of its 2π-shifts lies inside the mesh.
class MeshWorld final : public geometry::CollisionChecker {
 public:
  /// Meshes every zone (obstacle index i = zone i) and builds the BVHs and the broadphase. Zones
  /// with the same range function (geometry::sameRangeFunction) share one mesh, one BVH and one
  /// point-in-solid locator, placed at each centre by translation (meshZoneShapes); queries move
  /// into the shape's frame with the rounding covered (docs/mesh_error_bound.md, "Shared meshes").
  /// Throws MeshError if a mesh is degenerate, a BVH build fails, or FCL does not support the
  /// query pair this world relies on (checked by a self-test); std::invalid_argument for bad
  /// options.
  MeshWorld(const std::vector<geometry::EngagementZone>& zones, const geometry::Domain& domain,
            const MeshWorldOptions& options = {});
  ~MeshWorld();
  MeshWorld(const MeshWorld&) = delete;
  MeshWorld& operator=(const MeshWorld&) = delete;

  /// Adds a closed external mesh (lifted frame) as one more obstacle with the next index.
  /// Validated with validateClosedMesh (MeshError naming `name` otherwise). Not thread-safe:
  /// call before any concurrent query.
  void addObstacle(const std::string& name, const TriangleMesh& mesh);

  /// Number of obstacles: the zones first (obstacle i = zone i), then each addObstacle() in order.
  std::size_t obstacleCount() const;
  /// Name of obstacle `index` ("ez_<i>" for zone i, else the name given to addObstacle()).
  /// Throws std::out_of_range for index ≥ obstacleCount().
  const std::string& obstacleName(std::size_t index) const;
  /// The closed mesh of obstacle `index` (lifted frame: x, y LU; ψ rad), as queried: a zone's
  /// shared mesh translated to its centre (a copy). Throws std::out_of_range for index ≥
  /// obstacleCount().
  TriangleMesh obstacleMesh(std::size_t index) const;
  /// Total number of triangles over all obstacles (each instance of a shared mesh counted).
  std::size_t triangleCount() const;
  /// Number of distinct meshes held: one per zone shape (geometry::sameRangeFunction) plus one
  /// per addObstacle(). Build time and memory grow with this, not with obstacleCount().
  std::size_t shapeCount() const;
  /// Wall-clock seconds spent meshing and building BVHs in the constructor.
  double buildSeconds() const;
  /// The closed operating domain (LU) that states and pieces must stay in.
  const geometry::Domain& domain() const;
  /// The options the world was built with.
  const MeshWorldOptions& options() const;

  /// Index of the lowest-indexed obstacle whose solid contains the state, or −1 (ignores the
  /// domain).
  int obstacleContaining(const geometry::LiftedState& state) const;
  /// Free = finite, inside the domain and inside no obstacle.
  geometry::CollisionResult checkState(const geometry::LiftedState& state) const override;
  /// Free = the piece stays in the domain (exact) and its conservative cover (capsules along the
  /// segment, or along chords of the helix) touches no obstacle surface and starts inside none.
  /// Never a false "free" for the meshes held: a capsule is reported touching when its axis lies
  /// within radius + 1e-9 LU of a triangle (the 1e-9 absorbs rounding).
  /// On a hit, `zone` is the obstacle hit by the earliest cover element (lowest index on ties)
  /// and `arc_length` that element's start.
  geometry::CollisionResult checkPiece(const geometry::MotionPiece& piece) const override;
  /// checkPiece(piece).free, sooner: a domain exit or the first obstacle found touching the
  /// cover ends the query (no search for the earliest hit).
  bool isPieceFree(const geometry::MotionPiece& piece) const override;
  std::string name() const override { return geometry::checkerKindName(geometry::CheckerKind::kMesh); }

 private:
  /// Both piece queries; with `verdict_only` the result says only whether the piece is free.
  geometry::CollisionResult pieceQuery(const geometry::MotionPiece& piece, bool verdict_only) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ezlift::meshes
