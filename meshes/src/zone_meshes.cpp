#include "ezlift/meshes/zone_meshes.h"

#include "ezlift/geometry/input_error.h"

namespace ezlift::meshes {

std::string zoneMeshName(std::size_t index) { return "ez_" + std::to_string(index); }

std::vector<NamedMesh> meshZones(const std::vector<geometry::EngagementZone>& zones,
                                 const ZoneMeshOptions& options) {
  std::vector<NamedMesh> out;
  out.reserve(zones.size());
  for (std::size_t i = 0; i < zones.size(); ++i) {
    out.push_back(NamedMesh{zoneMeshName(i), meshZone(zones[i], options).mesh});
  }
  return out;
}

std::size_t estimateZoneMeshTriangles(const std::vector<geometry::EngagementZone>& zones,
                                      const ZoneMeshOptions& options) {
  if (zones.empty()) return 0;
  std::size_t widest = 0;
  for (std::size_t i = 1; i < zones.size(); ++i) {
    if (zones[i].range().maxRange() > zones[widest].range().maxRange()) widest = i;
  }
  return meshZone(zones[widest], options).mesh.triangles.size() * zones.size();
}

void requireMeshableZones(const std::vector<geometry::EngagementZone>& zones, const ZoneMeshOptions& options,
                          const std::string& source) {
  const std::size_t estimate = estimateZoneMeshTriangles(zones, options);
  if (estimate > kMaxZoneMeshTriangles) {
    throw InputError(source, "zones",
                     std::to_string(zones.size()) + " zones would need about " + std::to_string(estimate) +
                         " mesh triangles at max_error " + std::to_string(options.max_error) + " (limit " +
                         std::to_string(kMaxZoneMeshTriangles) + "): use fewer zones or a larger --max-error");
  }
}

}  // namespace ezlift::meshes
