// Fuzz target: the mesh importer (meshes/mesh_io.h importMeshes, through assimp).
// The first byte picks the file extension (.obj .stl .ply .gltf .glb .off), the rest is the
// file. Properties: importMeshes either throws InputError or MeshError with a one-line message,
// or returns named meshes that each pass validateClosedMesh (closed, consistently oriented).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "ezlift/io/input_error.h"
#include "ezlift/meshes/mesh_io.h"
#include "ezlift/meshes/triangle_mesh.h"
#include "fuzz_check.h"

using namespace ezlift;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kExtensions[] = {".obj", ".stl", ".ply", ".gltf", ".glb", ".off"};
  if (size < 1) return 0;
  const std::string ext = kExtensions[data[0] % 6];
  const std::string path = "/tmp/ezlift_fuzz_mesh_" + std::to_string(::getpid()) + ext;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  std::string error;
  try {
    const auto meshes = meshes::importMeshes(path);
    FUZZ_CHECK(!meshes.empty(), "importMeshes returned no mesh without an error");
    for (const auto& m : meshes) meshes::validateClosedMesh(m.mesh, m.name);
  } catch (const InputError& e) {
    error = e.what();
  } catch (const meshes::MeshError& e) {
    error = e.what();
  }
  std::remove(path.c_str());
  FUZZ_CHECK(error.find('\n') == std::string::npos, "multi-line error: %s", error.c_str());
  return 0;
}
