#pragma once
/// \file checker_factory.h
/// The one place a collision checker is built from its kind (geometry/checker_kind.h): the
/// analytic checker, or a mesh world after the memory guard that turns an unmeshable scenario
/// into a one-line input error. The CLI, the Python bindings and the studies build their
/// checkers here.

#include <memory>
#include <string>
#include <vector>

#include "ezlift/geometry/checker_kind.h"
#include "ezlift/geometry/collision_checker.h"
#include "ezlift/geometry/domain.h"
#include "ezlift/geometry/engagement_zone.h"
#include "ezlift/meshes/mesh_world.h"

namespace ezlift::meshes {

/// A mesh world over `zones` and `domain` at `options` (MeshWorld's constructor), after
/// requireMeshableWorld(zones, {options.max_error}, source): throws InputError(source, "zones",
/// ...) when the world would exceed kMaxZoneMeshTriangles, before anything is meshed.
/// A tolerance that is not finite and > 0, or that the mesher refuses (too small for a zone:
/// more than kMaxZoneMeshSteps vertices per ring), throws InputError("<argument>",
/// `tolerance_field`, reason): the caller names its option ("--max-error", "max_error").
/// Throws MeshError as MeshWorld. Thread-safe (builds a new world).
std::unique_ptr<MeshWorld> makeMeshWorld(const std::vector<geometry::EngagementZone>& zones,
                                         const geometry::Domain& domain, const MeshWorldOptions& options,
                                         const std::string& source, const std::string& tolerance_field = "max_error");

/// The checker of `kind` over `zones` and `domain`: geometry::AnalyticChecker for kAnalytic
/// (`options`, `source` and `tolerance_field` unused), makeMeshWorld(zones, domain, options,
/// source, tolerance_field) for kMesh (same errors). Its name() is checkerKindName(kind).
/// Thread-safe.
std::unique_ptr<geometry::CollisionChecker> makeChecker(geometry::CheckerKind kind,
                                                        const std::vector<geometry::EngagementZone>& zones,
                                                        const geometry::Domain& domain,
                                                        const MeshWorldOptions& options, const std::string& source,
                                                        const std::string& tolerance_field = "max_error");

}  // namespace ezlift::meshes
