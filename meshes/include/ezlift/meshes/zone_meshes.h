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

/// Conservative meshes of all zones (see cardioid_mesher.h), named zoneMeshName(i), in order.
/// Throws std::invalid_argument for bad options (e.g. max_error ≤ 0).
/// Thread-safe.
std::vector<NamedMesh> meshZones(const std::vector<geometry::EngagementZone>& zones,
                                 const ZoneMeshOptions& options = {});

/// Largest total zone-mesh size (triangles) that requireMeshableZones accepts: about 12 GB
/// as a MeshWorld (measured ≈ 600 bytes per triangle with FCL's BVHs and their one-cache-line
/// node copies, 3.3 MB per zone at the default max_error), so about 3 600 zones at max_error
/// 1e-3 and 36 000 at 1e-2.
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

}  // namespace ezlift::meshes
