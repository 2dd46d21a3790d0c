#pragma once
/// \file zone_meshes.h
/// Meshing every zone of a scenario at once, with the names used in exported files.

#include <cstddef>
#include <string>
#include <vector>

#include "ezlift/geometry/engagement_zone.h"
#include "ezlift/meshes/cardioid_mesher.h"
#include "ezlift/meshes/mesh_io.h"

namespace ezlift::meshes {

/// The name of zone `index` in exported files and reports: "ez_<index>".
std::string zoneMeshName(std::size_t index);

/// What zoneMeshesByIndex does with a mesh whose name is not zoneMeshName(i) for any i.
enum class OtherMeshNames {
  kIgnore,  ///< skip it (a file that also holds obstacles, e.g. `ezlift mesh --obstacle`)
  kRefuse,  ///< an input error: the file must hold the zone meshes only
};

/// Zone i's mesh among `named`, for every i < zone_count: the one named zoneMeshName(i)
/// (element i points into `named`). Throws InputError(source, field, reason) when a zone has no
/// mesh, a zone's name appears twice, a name `ez_<i>` has i ≥ zone_count, or (kRefuse) a mesh has
/// another name. Pure.
std::vector<const NamedMesh*> zoneMeshesByIndex(const std::vector<NamedMesh>& named, std::size_t zone_count,
                                                const std::string& source, const std::string& field,
                                                OtherMeshNames others);

/// The zones of a scenario grouped by shape: zones whose range functions are the same
/// (geometry::sameRangeFunction) share one mesh, built once with its centre at the origin.
struct ZoneShapes {
  /// One conservative mesh per distinct shape, centred at (0, 0) (see cardioid_mesher.h). Its
  /// rounding allowance covers the largest centre among the zones that use it
  /// (ZoneMeshOptions::center_allowance), so each translated copy keeps the proven bound.
  std::vector<ZoneMesh> shapes;
  /// shape_of_zone[i]: index into `shapes` of zone i.
  std::vector<std::size_t> shape_of_zone;
};

/// shape_of_zone of meshZoneShapes without meshing (index of each zone's shape, numbered in
/// order of first use). Thread-safe.
std::vector<std::size_t> groupZoneShapes(const std::vector<geometry::EngagementZone>& zones);

/// Groups `zones` by shape and meshes each shape once (cost grows with the number of distinct
/// shapes, not zones). Throws std::invalid_argument for bad options (e.g. max_error ≤ 0).
/// Thread-safe.
ZoneShapes meshZoneShapes(const std::vector<geometry::EngagementZone>& zones, const ZoneMeshOptions& options = {});

/// A copy of `mesh` moved by (offset.x, offset.y) in the plane (ψ unchanged; each vertex
/// coordinate rounded once). Pure and thread-safe.
TriangleMesh translatedMesh(const TriangleMesh& mesh, const Eigen::Vector2d& offset);

/// Conservative meshes of all zones (see cardioid_mesher.h), named zoneMeshName(i), in order:
/// each zone's shape from meshZoneShapes translated to its centre.
/// Throws std::invalid_argument for bad options (e.g. max_error ≤ 0).
/// Thread-safe.
std::vector<NamedMesh> meshZones(const std::vector<geometry::EngagementZone>& zones,
                                 const ZoneMeshOptions& options = {});

/// Largest total zone-mesh size (triangles) that requireMeshableZones (every zone's copy, as
/// exported) and requireMeshableWorld (one mesh per distinct shape) accept (why this value:
/// docs/design_notes.md, "Zone-mesh triangle limit").
inline constexpr std::size_t kMaxZoneMeshTriangles = 20000000;

/// The total triangle count of meshZones(zones, options), from each distinct zone shape's ring
/// size (zoneMeshRingSize, sized at the shape's farthest centre; no mesh is built).
/// Throws std::invalid_argument for bad options.
std::size_t estimateZoneMeshTriangles(const std::vector<geometry::EngagementZone>& zones,
                                      const ZoneMeshOptions& options = {});

/// Throws InputError(source, "zones", ...) when estimateZoneMeshTriangles exceeds
/// kMaxZoneMeshTriangles: meshing them would run out of memory instead of failing cleanly.
void requireMeshableZones(const std::vector<geometry::EngagementZone>& zones, const ZoneMeshOptions& options,
                          const std::string& source);

/// The triangles a MeshWorld over `zones` holds (one mesh per distinct shape): the sum over
/// the distinct shapes of each one's mesh size (zoneMeshRingSize at the shape's farthest
/// centre; no mesh is built). Throws std::invalid_argument for bad options.
std::size_t estimateMeshWorldTriangles(const std::vector<geometry::EngagementZone>& zones,
                                       const ZoneMeshOptions& options = {});

/// As requireMeshableZones, for a MeshWorld (estimateMeshWorldTriangles against
/// kMaxZoneMeshTriangles): exporting every zone may need more.
void requireMeshableWorld(const std::vector<geometry::EngagementZone>& zones, const ZoneMeshOptions& options,
                          const std::string& source);

}  // namespace ezlift::meshes
