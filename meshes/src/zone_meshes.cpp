#include "ezlift/meshes/zone_meshes.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "ezlift/io/input_error.h"

namespace ezlift::meshes {

std::string zoneMeshName(std::size_t index) { return "ez_" + std::to_string(index); }

std::vector<const NamedMesh*> zoneMeshesByIndex(const std::vector<NamedMesh>& named, std::size_t zone_count,
                                                const std::string& source, const std::string& field,
                                                OtherMeshNames others) {
  const std::string zones_text = std::to_string(zone_count) + (zone_count == 1 ? " zone" : " zones");
  std::vector<const NamedMesh*> of_zone(zone_count, nullptr);
  for (const NamedMesh& m : named) {
    // ez_<i> with i in zoneMeshName's spelling (no sign, no leading zero, at most 9 digits).
    const std::string digits = m.name.rfind("ez_", 0) == 0 ? m.name.substr(3) : std::string();
    const bool number = !digits.empty() && digits.size() <= 9 && digits.find_first_not_of("0123456789") == std::string::npos;
    const std::size_t i = number ? std::stoul(digits) : 0;
    if (!number || m.name != zoneMeshName(i)) {
      if (others == OtherMeshNames::kIgnore) continue;
      throw InputError(source, field, "mesh '" + m.name + "' is not a zone mesh (ez_<i>; the scenario has " + zones_text + ")");
    }
    if (i >= zone_count) throw InputError(source, field, "mesh '" + m.name + "': the scenario has " + zones_text);
    if (of_zone[i]) throw InputError(source, field, "mesh '" + m.name + "' appears twice");
    of_zone[i] = &m;
  }
  for (std::size_t i = 0; i < zone_count; ++i) {
    if (!of_zone[i]) {
      throw InputError(source, field, "no mesh '" + zoneMeshName(i) + "' for zone " + std::to_string(i) + " (the scenario has " +
                                          zones_text + ")");
    }
  }
  return of_zone;
}

namespace {

// Zones grouped by shape: the index of each zone's shape and the first zone of every shape.
struct Grouping {
  std::vector<std::size_t> shape_of_zone;
  std::vector<std::size_t> representative;
};

Grouping group(const std::vector<geometry::EngagementZone>& zones) {
  // The same model object first (no parameter lists built), then name + parameters.
  std::map<const geometry::RangeModel*, std::size_t> by_object;
  std::map<std::pair<std::string, std::vector<double>>, std::size_t> by_parameters;
  Grouping g;
  g.shape_of_zone.reserve(zones.size());
  for (std::size_t i = 0; i < zones.size(); ++i) {
    const geometry::RangeModel* model = &zones[i].range();
    std::size_t shape = g.representative.size();
    const auto known = by_object.find(model);
    if (known != by_object.end()) {
      shape = known->second;
    } else {
      std::vector<double> parameters = model->shapeParameters();
      if (!parameters.empty()) {
        auto key = std::make_pair(model->name(), std::move(parameters));
        const auto found = by_parameters.find(key);
        // The check keeps sameRangeFunction the one definition of "same shape" (the map's
        // ordering alone would also merge, e.g., −0 and +0 the way == does, but not NaNs).
        if (found != by_parameters.end() &&
            geometry::sameRangeFunction(zones[g.representative[found->second]].range(), *model)) {
          shape = found->second;
        } else if (found == by_parameters.end()) {
          by_parameters.emplace(std::move(key), shape);
        }
      }
      by_object.emplace(model, shape);
    }
    if (shape == g.representative.size()) g.representative.push_back(i);
    g.shape_of_zone.push_back(shape);
  }
  return g;
}

}  // namespace

std::vector<std::size_t> groupZoneShapes(const std::vector<geometry::EngagementZone>& zones) {
  return group(zones).shape_of_zone;
}

ZoneShapes meshZoneShapes(const std::vector<geometry::EngagementZone>& zones, const ZoneMeshOptions& options) {
  Grouping g = group(zones);
  const std::vector<std::size_t>& representative = g.representative;
  // The largest max(|x_c|, |y_c|) among each shape's zones: its rounding allowance.
  std::vector<double> allowance(representative.size(), 0.0);
  for (std::size_t i = 0; i < zones.size(); ++i) {
    const Eigen::Vector2d& c = zones[i].center();
    double& a = allowance[g.shape_of_zone[i]];
    a = std::max({a, std::abs(c.x()), std::abs(c.y())});
  }
  ZoneShapes out;
  out.shape_of_zone = std::move(g.shape_of_zone);
  out.shapes.reserve(representative.size());
  for (std::size_t s = 0; s < representative.size(); ++s) {
    ZoneMeshOptions o = options;
    o.center_allowance = std::max(o.center_allowance, allowance[s]);
    const geometry::EngagementZone at_origin(Eigen::Vector2d::Zero(), zones[representative[s]].rangePtr());
    out.shapes.push_back(meshZone(at_origin, o));
  }
  return out;
}

TriangleMesh translatedMesh(const TriangleMesh& mesh, const Eigen::Vector2d& offset) {
  TriangleMesh out;
  out.triangles = mesh.triangles;
  out.vertices.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) out.vertices.emplace_back(v.x() + offset.x(), v.y() + offset.y(), v.z());
  return out;
}

std::vector<NamedMesh> meshZones(const std::vector<geometry::EngagementZone>& zones,
                                 const ZoneMeshOptions& options) {
  const ZoneShapes shapes = meshZoneShapes(zones, options);
  std::vector<NamedMesh> out;
  out.reserve(zones.size());
  for (std::size_t i = 0; i < zones.size(); ++i) {
    out.push_back(NamedMesh{zoneMeshName(i), translatedMesh(shapes.shapes[shapes.shape_of_zone[i]].mesh, zones[i].center())});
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

std::size_t estimateMeshWorldTriangles(const std::vector<geometry::EngagementZone>& zones,
                                       const ZoneMeshOptions& options) {
  // One mesh per distinct shape (meshZoneShapes), each sized at its farthest centre. Not the
  // average zone's size times the shape count: a few large shapes among many identical small
  // zones would be underestimated by the ratio of zones to large shapes.
  const Grouping g = group(zones);
  std::vector<std::size_t> farthest = g.representative;  // per shape: the zone of largest |centre|
  const auto magnitude = [&zones](std::size_t i) {
    return std::max(std::abs(zones[i].center().x()), std::abs(zones[i].center().y()));
  };
  for (std::size_t i = 0; i < zones.size(); ++i) {
    std::size_t& f = farthest[g.shape_of_zone[i]];
    if (magnitude(i) > magnitude(f)) f = i;
  }
  std::size_t total = 0;
  for (std::size_t f : farthest) {
    const std::size_t n = static_cast<std::size_t>(zoneMeshRingSize(zones[f], options));
    total += 2 * n * (n + 3);
  }
  return total;
}

void requireMeshableWorld(const std::vector<geometry::EngagementZone>& zones, const ZoneMeshOptions& options,
                          const std::string& source) {
  const std::size_t estimate = estimateMeshWorldTriangles(zones, options);
  if (estimate > kMaxZoneMeshTriangles) {
    throw InputError(source, "zones",
                     std::to_string(zones.size()) + " zones of " + std::to_string(group(zones).representative.size()) +
                         " distinct shapes would need about " + std::to_string(estimate) +
                         " mesh triangles at max_error " + std::to_string(options.max_error) + " (limit " +
                         std::to_string(kMaxZoneMeshTriangles) + "): use fewer zones or a larger --max-error");
  }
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
