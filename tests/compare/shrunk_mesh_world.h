#pragma once
// Test-only: a deliberately NON-conservative mesh world, injected into compare's entry point
// (compareCheckers' MeshWorldBuilder) and the plan-level harness, so the tests see the
// disagreement they must report (analytic-only hits, exit code 4). Not part of any library.
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <vector>

#include "ezlift/compare/checker_comparison.h"
#include "ezlift/meshes/cardioid_mesher.h"
#include "ezlift/meshes/mesh_world.h"
#include "ezlift/meshes/zone_meshes.h"

namespace ezlift::test {

// Scales every vertex of `mesh` about the vertical axis through `center` by `factor` in x and y
// (ψ unchanged). factor < 1 turns a conservative zone mesh into one that misses part of its zone.
inline void shrinkAboutAxis(meshes::TriangleMesh& mesh, const Eigen::Vector2d& center, double factor) {
  if (!(factor > 0.0)) throw std::invalid_argument("shrinkAboutAxis: factor must be > 0");
  for (auto& v : mesh.vertices) {
    v.x() = center.x() + factor * (v.x() - center.x());
    v.y() = center.y() + factor * (v.y() - center.y());
  }
}

// A world without zones holding each zone's conservative mesh shrunk by `factor` as external
// obstacle i (= zone i). External obstacles are treated as 2π-periodic, so queries still see
// the (shrunk) tube across the heading seam.
inline std::unique_ptr<meshes::MeshWorld> shrunkMeshWorld(const std::vector<geometry::EngagementZone>& zones,
                                                          const geometry::Domain& domain,
                                                          const meshes::MeshWorldOptions& options, double factor) {
  auto world = std::make_unique<meshes::MeshWorld>(std::vector<geometry::EngagementZone>{}, domain, options);
  for (std::size_t i = 0; i < zones.size(); ++i) {
    meshes::ZoneMesh zm = meshes::meshZone(zones[i], meshes::ZoneMeshOptions{options.max_error});
    shrinkAboutAxis(zm.mesh, zones[i].center(), factor);
    world->addObstacle(meshes::zoneMeshName(i), zm.mesh);
  }
  return world;
}

// The builder compareCheckers takes, for shrunkMeshWorld(..., factor).
inline compare::MeshWorldBuilder shrunkMeshWorlds(double factor) {
  return [factor](const std::vector<geometry::EngagementZone>& zones, const geometry::Domain& domain,
                  const meshes::MeshWorldOptions& options) { return shrunkMeshWorld(zones, domain, options, factor); };
}

}  // namespace ezlift::test
