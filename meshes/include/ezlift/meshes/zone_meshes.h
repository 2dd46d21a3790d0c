#pragma once
/// \file zone_meshes.h
/// Meshing every zone of a scenario at once, with the names used in exported files.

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

}  // namespace ezlift::meshes
