// Mesh export through assimp (mesh_io.h): the output checks, the scene, the atomic file set.
#include "ezlift/meshes/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>

#include "ezlift/io/atomic_file.h"
#include "ezlift/io/input_error.h"
#include "ezlift/io/text_file.h"
#include "mesh_io_detail.h"

namespace ezlift::meshes {

namespace fs = std::filesystem;
using namespace detail;

namespace {

/// assimp export format id for each format.
const char* exportId(MeshFormat format) {
  switch (format) {
    case MeshFormat::Obj: return "objnomtl";   // single file: no .mtl beside it
    case MeshFormat::StlBinary: return "stlb";
    case MeshFormat::Ply: return "plyb";
    case MeshFormat::Gltf2: return "gltf2";    // "gltf" would be glTF 1.0
    case MeshFormat::Glb2: return "glb2";
  }
  return "";
}

bool formatHasLines(MeshFormat format) {
  return format == MeshFormat::Obj || format == MeshFormat::Gltf2 || format == MeshFormat::Glb2;
}

// ---- scene building --------------------------------------------------------------------

aiVector3D toAi(const Eigen::Vector3d& v) {
  return aiVector3D(static_cast<ai_real>(v.x()), static_cast<ai_real>(v.y()),
                    static_cast<ai_real>(v.z()));
}

aiMesh* newTriangleMesh(const TriangleMesh& m, const std::string& name, unsigned material) {
  auto mesh = std::make_unique<aiMesh>();
  mesh->mName = aiString(name);
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  mesh->mMaterialIndex = material;
  mesh->mNumVertices = static_cast<unsigned>(m.vertices.size());
  mesh->mVertices = new aiVector3D[m.vertices.size()];
  for (std::size_t i = 0; i < m.vertices.size(); ++i) mesh->mVertices[i] = toAi(m.vertices[i]);
  mesh->mNumFaces = static_cast<unsigned>(m.triangles.size());
  mesh->mFaces = new aiFace[m.triangles.size()];
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    aiFace& f = mesh->mFaces[i];
    f.mNumIndices = 3;
    f.mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) f.mIndices[k] = static_cast<unsigned>(m.triangles[i][k]);
  }
  return mesh.release();
}

aiMesh* newLineMesh(const std::vector<Eigen::Vector3d>& points, const std::string& name,
                    unsigned material) {
  auto mesh = std::make_unique<aiMesh>();
  mesh->mName = aiString(name);
  mesh->mPrimitiveTypes = aiPrimitiveType_LINE;
  mesh->mMaterialIndex = material;
  mesh->mNumVertices = static_cast<unsigned>(points.size());
  mesh->mVertices = new aiVector3D[points.size()];
  for (std::size_t i = 0; i < points.size(); ++i) mesh->mVertices[i] = toAi(points[i]);
  mesh->mNumFaces = static_cast<unsigned>(points.size() - 1);
  mesh->mFaces = new aiFace[points.size() - 1];
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    aiFace& f = mesh->mFaces[i];
    f.mNumIndices = 2;
    f.mIndices = new unsigned[2]{static_cast<unsigned>(i), static_cast<unsigned>(i + 1)};
  }
  return mesh.release();
}

aiMaterial* newMaterial(const char* name, float r, float g, float b) {
  auto* mat = new aiMaterial;
  const aiString n(name);
  mat->AddProperty(&n, AI_MATKEY_NAME);
  const aiColor3D c(r, g, b);
  mat->AddProperty(&c, 1, AI_MATKEY_COLOR_DIFFUSE);
  return mat;
}

/// One scene: materials 0 (zones) and 1 (path), a root with one child node per mesh.
std::unique_ptr<aiScene> buildScene(std::vector<std::unique_ptr<aiMesh>> meshes) {
  auto scene = std::make_unique<aiScene>();
  // The meshes share no vertices between faces' corners only by index: assimp's STL exporter
  // writes wrong facet normals for indexed meshes unless the scene says it is non-verbose.
  scene->mFlags = AI_SCENE_FLAGS_NON_VERBOSE_FORMAT;
  // At least one material is required (the OBJ exporter crashes without one).
  scene->mNumMaterials = 2;
  scene->mMaterials = new aiMaterial*[2];
  scene->mMaterials[0] = newMaterial("ezlift_zone", 0.8f, 0.2f, 0.2f);
  scene->mMaterials[1] = newMaterial("ezlift_path", 0.1f, 0.3f, 0.9f);
  scene->mNumMeshes = static_cast<unsigned>(meshes.size());
  scene->mMeshes = new aiMesh*[meshes.size()];
  for (std::size_t i = 0; i < meshes.size(); ++i) scene->mMeshes[i] = meshes[i].release();
  scene->mRootNode = new aiNode("ezlift");
  scene->mRootNode->mNumChildren = static_cast<unsigned>(meshes.size());
  scene->mRootNode->mChildren = new aiNode*[meshes.size()];
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    auto* node = new aiNode(scene->mMeshes[i]->mName.C_Str());
    node->mParent = scene->mRootNode;
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1]{static_cast<unsigned>(i)};
    scene->mRootNode->mChildren[i] = node;
  }
  return scene;
}

/// x rounded to float. The volatile keeps GCC 12 at -O2 from dropping the rounding: its SLP
/// vectoriser turned (double)(float)x on a vector's components into x (seen with Eigen's
/// v.cast<float>().cast<double>() and with a plain loop).
double roundToFloat(double x) {
  volatile float f = static_cast<float>(x);
  return static_cast<double>(f);
}

/// A mesh rounded to float, as every format stores it.
TriangleMesh roundedToFloat(const TriangleMesh& m) {
  TriangleMesh r = m;
  for (auto& v : r.vertices) {
    for (int k = 0; k < 3; ++k) v[k] = roundToFloat(v[k]);
  }
  return r;
}

/// Throws MeshError unless `m` is valid both as given and after rounding to float.
void validateForExport(const TriangleMesh& m, const std::string& name) {
  validateClosedMesh(m, name);
  for (const auto& v : m.vertices) {
    if (v.cwiseAbs().maxCoeff() > static_cast<double>(std::numeric_limits<float>::max())) {
      throw MeshError("mesh '" + name + "': coordinate beyond float range");
    }
  }
  try {
    validateClosedMesh(roundedToFloat(m), name);
  } catch (const MeshError& e) {
    throw MeshError(std::string(e.what()) + " (after rounding to float precision)");
  }
}

void extendBox(Eigen::AlignedBox3d& box, const std::vector<Eigen::Vector3d>& points) {
  for (const auto& p : points) box.extend(p);
}

}  // namespace

MeshFormat meshFormatForPath(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".obj") return MeshFormat::Obj;
  if (ext == ".stl") return MeshFormat::StlBinary;
  if (ext == ".ply") return MeshFormat::Ply;
  if (ext == ".gltf") return MeshFormat::Gltf2;
  if (ext == ".glb") return MeshFormat::Glb2;
  throw InputError(path, kOutputField,
                   "unsupported extension '" + ext +
                       "' (expected .obj, .stl, .ply, .gltf or .glb)");
}

MeshFormat checkMeshOutput(const std::string& path, const std::string& field) {
  MeshFormat format;
  try {
    format = meshFormatForPath(path);
  } catch (const InputError& e) {
    throw InputError(path, field, e.reason());
  }
  // The same rule as every text output (io/text_file.h): a regular file is replaced
  // through a temporary name, a device or FIFO is written in place, nothing new in /dev.
  if (io::checkOutputFile(path, field) == io::OutputKind::kInPlace && format == MeshFormat::Gltf2) {
    throw InputError(path, field, "a .gltf writes its buffers to a .bin file beside it: not possible for a device or FIFO (use .glb)");
  }
  return format;
}

void exportMeshes(const std::string& path, const std::vector<NamedMesh>& meshes,
                  const std::optional<PathGeometry>& path_geometry) {
  const MeshFormat format = checkMeshOutput(path, kOutputField);
  // ---- what to write
  if (meshes.empty() && !path_geometry) throw MeshError("nothing to export: no meshes and no path");
  std::vector<std::string> names;
  Eigen::AlignedBox3d box;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const std::string name = meshes[i].name.empty() ? "ez_" + std::to_string(i) : meshes[i].name;
    if (path_geometry && name == kPathMeshName) {
      throw MeshError("mesh 'path': the name is reserved for the path");
    }
    validateForExport(meshes[i].mesh, name);
    names.push_back(name);
    extendBox(box, meshes[i].mesh.vertices);
  }

  std::vector<std::unique_ptr<aiMesh>> ai_meshes;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    ai_meshes.emplace_back(newTriangleMesh(meshes[i].mesh, names[i], 0));
  }
  if (path_geometry) {
    const double r = path_geometry->tube_radius;
    if (!(r >= 0.0) || !std::isfinite(r)) {
      throw MeshError("mesh 'path': tube radius must be finite and non-negative");
    }
    const std::vector<Eigen::Vector3d> pts = dropDuplicatePoints(path_geometry->points, kPathMeshName);
    extendBox(box, pts);
    if (r == 0.0 && formatHasLines(format)) {
      for (const auto& q : pts) {
        if (q.cwiseAbs().maxCoeff() > static_cast<double>(std::numeric_limits<float>::max())) {
          throw MeshError("mesh 'path': coordinate beyond float range");
        }
      }
      ai_meshes.emplace_back(newLineMesh(pts, kPathMeshName, 1));
    } else {
      const double radius = r > 0.0 ? r : 1e-3 * box.diagonal().norm();
      TriangleMesh tube;
      try {
        tube = tubeAroundPolyline(pts, radius);
      } catch (const MeshError& e) {
        throw MeshError(std::string("mesh 'path': cannot build its tube: ") + e.what());
      }
      validateForExport(tube, kPathMeshName);
      ai_meshes.emplace_back(newTriangleMesh(tube, kPathMeshName, 1));
    }
  }
  const std::unique_ptr<aiScene> scene = buildScene(std::move(ai_meshes));

  // ---- export into a fresh directory beside the target, then move into place (io/atomic_file.h;
  // a device or FIFO gets the main file copied in)
  io::AtomicFileSet staged(path, kOutputField);
  std::error_code ec;
  Assimp::Exporter exporter;
  if (exporter.Export(scene.get(), exportId(format), staged.stagedPath()) != AI_SUCCESS) {
    throw InputError(path, kOutputField, "cannot write: " + assimpMessage(exporter.GetErrorString()));
  }
  if (!fs::is_regular_file(staged.stagedPath(), ec)) {
    throw InputError(path, kOutputField, "cannot write: the exporter produced no file");
  }
  staged.commit();
}

}  // namespace ezlift::meshes
