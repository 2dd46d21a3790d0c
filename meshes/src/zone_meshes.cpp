#include "ezlift/meshes/zone_meshes.h"

#include "ezlift/geometry/input_error.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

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
  // The exact count, 2N(N + 3) per zone, from each zone's ring size. Zones of different models
  // need different N (a narrow BEZ with μ near 1 or a kinked table can need more than the widest
  // cardioid), so every distinct shape is sized; the centre only enters N through a rounding
  // allowance that grows with |centre|, so each shape is sized at its largest centre.
  struct Group {
    const geometry::EngagementZone* farthest;
    double magnitude;
    std::size_t count;
  };
  std::map<std::pair<std::string, std::vector<double>>, Group> shapes;
  std::size_t total = 0;
  for (const auto& z : zones) {
    const double m = std::max(std::abs(z.center().x()), std::abs(z.center().y()));
    std::vector<double> params = z.range().shapeParameters();
    if (params.empty()) {  // unknown shape: size this zone alone
      const std::size_t n = static_cast<std::size_t>(zoneMeshRingSize(z, options));
      total += 2 * n * (n + 3);
      continue;
    }
    auto [it, inserted] = shapes.try_emplace({z.range().name(), std::move(params)}, Group{&z, m, 0});
    if (!inserted && m > it->second.magnitude) {
      it->second.farthest = &z;
      it->second.magnitude = m;
    }
    ++it->second.count;
  }
  for (const auto& entry : shapes) {
    const std::size_t n = static_cast<std::size_t>(zoneMeshRingSize(*entry.second.farthest, options));
    total += 2 * n * (n + 3) * entry.second.count;
  }
  return total;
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
