#include "ezlift/meshes/checker_factory.h"

#include <cmath>
#include <stdexcept>

#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/io/input_error.h"
#include "ezlift/meshes/zone_meshes.h"

namespace ezlift::meshes {

std::unique_ptr<MeshWorld> makeMeshWorld(const std::vector<geometry::EngagementZone>& zones,
                                         const geometry::Domain& domain, const MeshWorldOptions& options,
                                         const std::string& source, const std::string& tolerance_field) {
  if (!std::isfinite(options.max_error) || !(options.max_error > 0.0)) {
    throw InputError("<argument>", tolerance_field, "must be a finite number > 0");
  }
  try {
    requireMeshableWorld(zones, ZoneMeshOptions{options.max_error}, source);
  } catch (const std::invalid_argument& e) {  // the ring size the tolerance needs is above the cap
    throw InputError("<argument>", tolerance_field, e.what());
  }
  return std::make_unique<MeshWorld>(zones, domain, options);
}

std::unique_ptr<geometry::CollisionChecker> makeChecker(geometry::CheckerKind kind,
                                                        const std::vector<geometry::EngagementZone>& zones,
                                                        const geometry::Domain& domain,
                                                        const MeshWorldOptions& options, const std::string& source,
                                                        const std::string& tolerance_field) {
  switch (kind) {
    case geometry::CheckerKind::kMesh: return makeMeshWorld(zones, domain, options, source, tolerance_field);
    case geometry::CheckerKind::kAnalytic: break;
  }
  return std::make_unique<geometry::AnalyticChecker>(zones, domain);
}

}  // namespace ezlift::meshes
