#include <chrono>
#include <cmath>
#include <iostream>

#include "commands.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/meshes/mesh_io.h"
#include "ezlift/meshes/zone_meshes.h"

namespace ezlift::cli {

int runMesh(const MeshOptions& options) {
  if (!std::isfinite(options.max_error) || options.max_error <= 0.0) {
    throw InputError("<argument>", "--max-error", "must be a finite number > 0");
  }
  // Validate the output before the (possibly long) meshing.
  (void)meshes::checkMeshOutput(options.output, "--output");
  {
    std::vector<NamedOutput> inputs;
    if (options.scenario) inputs.push_back({"--scenario", *options.scenario});
    for (const auto& m : options.obstacles) inputs.push_back({"--obstacle", m});
    requireOutputsAreNotInputs({{"--output", options.output}}, inputs);
  }
  const geometry::Scenario scenario =
      options.scenario ? geometry::loadScenario(*options.scenario) : geometry::defaultScenario();
  meshes::requireMeshableZones(scenario.zones, {options.max_error}, options.scenario.value_or("<default>"));
  std::vector<meshes::NamedMesh> obstacles;
  for (const auto& file : options.obstacles) {
    for (auto& m : meshes::importMeshes(file)) obstacles.push_back(std::move(m));
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<meshes::NamedMesh> all = meshes::meshZones(scenario.zones, {options.max_error});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::size_t triangles = 0;
  for (const auto& m : all) triangles += m.mesh.triangles.size();
  for (auto& m : obstacles) {
    m.name = "obstacle_" + std::to_string(&m - obstacles.data()) + (m.name.empty() ? "" : "_" + m.name);
    all.push_back(std::move(m));
  }
  meshes::exportMeshes(options.output, all);
  if (!options.quiet) {
    std::cerr << "ezlift mesh: " << scenario.zones.size() << " zones, " << triangles
              << " triangles (max_error " << options.max_error << " LU, " << seconds << " s)"
              << (obstacles.empty() ? "" : ", plus " + std::to_string(obstacles.size()) + " imported obstacles")
              << " -> " << options.output << "\n";
  }
  return kExitOk;
}

}  // namespace ezlift::cli
