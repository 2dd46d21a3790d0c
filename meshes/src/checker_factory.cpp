#include "ezlift/meshes/checker_factory.h"

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/meshes/zone_meshes.h"

namespace ezlift::meshes {

std::unique_ptr<MeshWorld> makeMeshWorld(const std::vector<geometry::EngagementZone>& zones,
                                         const geometry::Domain& domain, const MeshWorldOptions& options,
                                         const std::string& source) {
  requireMeshableWorld(zones, ZoneMeshOptions{options.max_error}, source);
  return std::make_unique<MeshWorld>(zones, domain, options);
}

std::unique_ptr<geometry::CollisionChecker> makeChecker(geometry::CheckerKind kind,
                                                        const std::vector<geometry::EngagementZone>& zones,
                                                        const geometry::Domain& domain,
                                                        const MeshWorldOptions& options, const std::string& source) {
  switch (kind) {
    case geometry::CheckerKind::kMesh: return makeMeshWorld(zones, domain, options, source);
    case geometry::CheckerKind::kAnalytic: break;
  }
  return std::make_unique<geometry::AnalyticChecker>(zones, domain);
}

}  // namespace ezlift::meshes
