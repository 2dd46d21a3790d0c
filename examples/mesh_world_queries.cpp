// Load a scenario, mesh its engagement zones, export them as OBJ, and query the FCL mesh world
// directly (no planner): states, a motion piece, and a comparison with the analytic checker on
// random pieces (the meshes are conservative: every analytic hit must be a mesh hit).
//
//   usage: example_mesh_world_queries [scenario.json] [zones.obj]
//          (defaults: the embedded default scenario, zones.obj in the working directory)
//   exit 0 = every check below held
#include <iostream>
#include <random>
#include <string>

#include <ezlift/geometry/analytic_checker.h>
#include <ezlift/geometry/angle.h>
#include <ezlift/geometry/default_scenario.h>
#include <ezlift/geometry/scenario_io.h>
#include <ezlift/meshes/mesh_io.h>
#include <ezlift/meshes/mesh_world.h>
#include <ezlift/meshes/zone_meshes.h>

namespace geo = ezlift::geometry;
namespace msh = ezlift::meshes;

int main(int argc, char** argv) {
  // 1. Load (strictly validated; a bad file throws ezlift::InputError "FILE: FIELD: REASON").
  const geo::Scenario scenario = argc > 1 ? geo::loadScenario(argv[1]) : geo::defaultScenario();
  const std::string obj_path = argc > 2 ? argv[2] : "zones.obj";

  // 2. Mesh every zone: closed meshes in the lifted frame (x, y LU; third axis psi rad) that
  //    contain the twisted cardioid and lie within max_error LU of it on every heading plane.
  msh::ZoneMeshOptions mesh_options;
  mesh_options.max_error = 1e-3;
  const std::vector<msh::NamedMesh> meshes = msh::meshZones(scenario.zones, mesh_options);
  std::size_t triangles = 0;
  for (const auto& m : meshes) triangles += m.mesh.triangles.size();

  // 3. Export (one named mesh "ez_<i>" per zone; written to a temporary file, then renamed) and
  //    read back.
  msh::exportMeshes(obj_path, meshes);
  const std::vector<msh::NamedMesh> reread = msh::importMeshes(obj_path);
  std::cout << "meshed " << meshes.size() << " zones (" << triangles << " triangles) into " << obj_path
            << ", read back " << reread.size() << " meshes\n";
  if (reread.size() != meshes.size()) return 1;

  // 4. The FCL world: one BVH per zone behind a broadphase. Queries are const and thread-safe.
  msh::MeshWorldOptions world_options;
  world_options.max_error = mesh_options.max_error;
  const msh::MeshWorld world(scenario.zones, scenario.domain, world_options);
  const geo::AnalyticChecker analytic(scenario.zones, scenario.domain);
  std::cout << "mesh world: " << world.obstacleCount() << " obstacles, " << world.triangleCount()
            << " triangles, built in " << world.buildSeconds() << " s\n";

  // A zone centre belongs to its solid at every heading; the start state is free.
  bool ok = world.checkState(scenario.start).free;
  if (!scenario.zones.empty()) {
    const Eigen::Vector2d c = scenario.zones[0].center();
    const int inside = world.obstacleContaining({c.x(), c.y(), 1.0});
    std::cout << "zone 0 centre at psi = 1 rad: inside obstacle " << inside << " ("
              << (inside >= 0 ? world.obstacleName(static_cast<std::size_t>(inside)) : "none") << ")\n";
    ok = ok && inside >= 0;
  }

  // 5. Random straight and helical pieces inside the domain: mesh vs analytic.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const geo::Domain& d = scenario.domain;
  int both_free = 0, both_hit = 0, mesh_only = 0, missed = 0;
  for (int i = 0; i < 500; ++i) {
    geo::MotionPiece piece;
    piece.start = {d.x_min + unit(rng) * d.width(), d.y_min + unit(rng) * d.height(), unit(rng) * geo::kTwoPi};
    piece.turn = static_cast<geo::Turn>(i % 3);  // Left, Straight, Right
    piece.length = 0.2 * unit(rng);               // LU
    piece.turn_radius = scenario.vehicle.turn_radius;
    const bool mesh_free = world.checkPiece(piece).free;
    const bool exact_free = analytic.checkPiece(piece).free;
    if (mesh_free && exact_free) ++both_free;
    if (!mesh_free && !exact_free) ++both_hit;
    if (!mesh_free && exact_free) ++mesh_only;  // conservative margin (at most ~max_error)
    if (mesh_free && !exact_free) ++missed;     // must never happen
  }
  std::cout << "500 random pieces: " << both_free << " free in both, " << both_hit << " hit in both, "
            << mesh_only << " hit only by the (conservative) mesh, " << missed << " missed by the mesh\n";
  return ok && missed == 0 ? 0 : 1;
}
