#include "ezlift/meshes/zone_meshes.h"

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

}  // namespace ezlift::meshes
