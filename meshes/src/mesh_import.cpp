// Mesh import through assimp (mesh_io.h): input guards, pipes, post-processing, validation.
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
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "ezlift/geometry/termination_cleanup.h"
#include "ezlift/io/atomic_file.h"
#include "ezlift/io/input_error.h"
#include "ezlift/io/text_file.h"
#include "mesh_input_guards.h"
#include "mesh_io_detail.h"

namespace ezlift::meshes {

namespace fs = std::filesystem;
using namespace detail;

namespace {

// ---- import helpers ----------------------------------------------------------------------

Eigen::Matrix4d toEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return e;
}

struct MeshInstance {
  unsigned mesh = 0;
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();
  std::string node_name;
};

void collectInstances(const aiNode* node, const Eigen::Matrix4d& parent,
                      std::vector<MeshInstance>& out) {
  const Eigen::Matrix4d global = parent * toEigen(node->mTransformation);
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    out.push_back({node->mMeshes[i], global, node->mName.C_Str()});
  }
  for (unsigned i = 0; i < node->mNumChildren; ++i) collectInstances(node->mChildren[i], global, out);
}

}  // namespace

namespace {

/// A pipe or character device (`--obstacle <(cat m.obj)`) can be read once only, and assimp
/// reads its input by name, more than once: read it once into a private copy (keeping the
/// extension, by which assimp picks its reader; without one assimp sniffs the content) and
/// import that, the errors naming the original.
std::vector<NamedMesh> importStreamedMeshes(const std::string& path) {
  const std::string bytes = io::readTextFile(path, kMaxStreamedMeshBytes);
  std::error_code ec;
  std::string templ = (fs::temp_directory_path(ec) / "ezlift-mesh-XXXXXX").string();
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  if (::mkdtemp(buf.data()) == nullptr) {
    throw InputError(path, kFileField, "cannot create a temporary directory: " + errnoText(errno));
  }
  const TempDirGuard tmp{fs::path(buf.data())};
  const geometry::TerminationCleanupPath cleanup(tmp.dir().string());
  const std::string copy = (tmp.dir() / ("input" + fs::path(path).extension().string())).string();
  io::writeFileAtomically(copy, bytes);
  try {
    return importMeshes(copy);
  } catch (const InputError& e) {
    throw InputError(path, e.field(), e.reason());
  } catch (const MeshError& e) {
    std::string what = e.what();
    if (what.rfind(copy, 0) == 0) what = path + what.substr(copy.size());
    throw MeshError(what);
  }
}

}  // namespace

std::vector<NamedMesh> importMeshes(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw InputError(path, kFileField, "no such file");
  if (fs::is_directory(st)) throw InputError(path, kFileField, "is a directory");
  if (fs::is_fifo(st) || fs::is_character_file(st)) return importStreamedMeshes(path);
  if (!fs::is_regular_file(st)) throw InputError(path, kFileField, "not a regular file");
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      const int err = errno;
      throw InputError(path, kFileField, "cannot read: " + errnoText(err));
    }
    if (in.peek() == std::ifstream::traits_type::eof()) {
      throw InputError(path, kFileField, "empty file");
    }
    std::string head(std::size_t{1} << 16, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    // assimp recognises PLY by its first token, whatever the extension.
    std::string magic = head.substr(0, 3);
    for (char& c : magic) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (magic == "ply") checkPly(path, head, fs::file_size(path, ec));
    // assimp picks its OFF reader by the extension, or by an "off" keyword when the extension
    // is unknown: check both.
    std::string first;
    for (std::size_t i = head.find_first_not_of(" \t\r\n"); i < head.size() && !std::isspace(static_cast<unsigned char>(head[i])); ++i) {
      first += static_cast<char>(std::toupper(static_cast<unsigned char>(head[i])));
    }
    // The keyword may have digits glued to it ("OFF555…": the fuzzer's .glb input renamed .xyz
    // asked for 18 GB) or before it ("4OFF"): any first token holding "OFF" counts.
    if (endsWithOffExtension(path) || first.find("OFF") != std::string::npos) {
      checkOffHeader(path, head, fs::file_size(path, ec));
    }
    // assimp recognises binary glTF by its magic "glTF", whatever the extension.
    if (head.compare(0, 4, "glTF") == 0) checkGlbHeader(path, fs::file_size(path, ec));
  }

  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS,
                              aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                  aiComponent_COLORS | aiComponent_TEXCOORDS);
  // Two steps. Debian's assimp keeps its internal assertions, and its triangulation aborts the
  // process when an importer flagged a mesh as holding polygons but it holds none (found by
  // fuzzing: tests/fuzz/corpus/mesh_import/regress_assimp_triangulate_assert). So: read and
  // validate (errors are exceptions inside assimp, a null scene here), make each mesh's
  // primitive-type flags exactly those of its faces, then post-process.
  checkAReaderOfTheExtensionRecognisesIt(importer, path);
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (scene == nullptr) {
    throw InputError(path, kFileField, "cannot parse: " + assimpMessage(importer.GetErrorString()));
  }
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    aiMesh* am = scene->mMeshes[i];
    if (am == nullptr) continue;
    unsigned types = 0;
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const unsigned n = am->mFaces[f].mNumIndices;
      if (n == 0) {  // assimp's validation lets these through, and its triangulation asserts on them
        throw InputError(path, kFileField, "mesh " + std::to_string(i) + ": face " + std::to_string(f) + " has no vertices");
      }
      types |= n == 1 ? aiPrimitiveType_POINT
                      : n == 2 ? aiPrimitiveType_LINE : n == 3 ? aiPrimitiveType_TRIANGLE : aiPrimitiveType_POLYGON;
    }
    am->mPrimitiveTypes = types | (am->mPrimitiveTypes & aiPrimitiveType_NGONEncodingFlag);
  }
  scene = importer.ApplyPostProcessing(aiProcess_RemoveComponent | aiProcess_JoinIdenticalVertices |
                                       aiProcess_Triangulate | aiProcess_SortByPType);
  if (scene == nullptr) {
    throw InputError(path, kFileField, "cannot process: " + assimpMessage(importer.GetErrorString()));
  }

  std::vector<MeshInstance> instances;
  if (scene->mRootNode != nullptr) {
    collectInstances(scene->mRootNode, Eigen::Matrix4d::Identity(), instances);
  }
  std::vector<int> uses(scene->mNumMeshes, 0);
  for (const auto& inst : instances) {
    if (inst.mesh < scene->mNumMeshes) ++uses[inst.mesh];
  }
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    if (uses[i] == 0) instances.push_back({i, Eigen::Matrix4d::Identity(), ""});  // not in a node
  }

  std::vector<NamedMesh> result;
  std::vector<int> seen(scene->mNumMeshes, 0);
  for (const auto& inst : instances) {
    if (inst.mesh >= scene->mNumMeshes) continue;
    const aiMesh* am = scene->mMeshes[inst.mesh];
    // SortByPType leaves one primitive type per mesh (plus flags such as the n-gon encoding
    // flag); points and lines are not obstacles.
    constexpr unsigned kTypes = aiPrimitiveType_POINT | aiPrimitiveType_LINE |
                                aiPrimitiveType_TRIANGLE | aiPrimitiveType_POLYGON;
    if (am == nullptr || (am->mPrimitiveTypes & kTypes) != aiPrimitiveType_TRIANGLE) continue;
    std::string name = am->mName.length > 0 ? am->mName.C_Str() : inst.node_name;
    if (name.empty()) name = "mesh_" + std::to_string(inst.mesh);
    if (name == kPathMeshName) continue;  // an exported path, not an obstacle
    if (seen[inst.mesh]++ > 0) name += "#" + std::to_string(seen[inst.mesh] - 1);

    NamedMesh nm{name, {}};
    TriangleMesh& m = nm.mesh;
    const Eigen::Matrix4d& tf = inst.transform;
    m.vertices.reserve(am->mNumVertices);
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& a = am->mVertices[v];
      m.vertices.push_back(tf.topLeftCorner<3, 3>() * Eigen::Vector3d(a.x, a.y, a.z) +
                           tf.topRightCorner<3, 1>());
    }
    const bool mirrored = tf.topLeftCorner<3, 3>().determinant() < 0.0;
    m.triangles.reserve(am->mNumFaces);
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) {
        throw MeshError(path + ": mesh '" + name + "': face " + std::to_string(f) +
                        " is not a triangle");
      }
      for (unsigned k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= am->mNumVertices) {
          throw MeshError(path + ": mesh '" + name + "': triangle " + std::to_string(f) +
                          " has an index out of range");
        }
      }
      std::array<int, 3> t{static_cast<int>(face.mIndices[0]), static_cast<int>(face.mIndices[1]),
                           static_cast<int>(face.mIndices[2])};
      if (mirrored) std::swap(t[1], t[2]);
      m.triangles.push_back(t);
    }
    // Accept an inward-oriented closed solid by flipping it; validation rejects everything else
    // (flipping changes neither watertightness, consistency nor degeneracy).
    if (signedVolume(m) < 0.0) {
      for (auto& t : m.triangles) std::swap(t[1], t[2]);
    }
    try {
      validateClosedMesh(m, name);
    } catch (const MeshError& e) {
      throw MeshError(path + ": " + e.what());
    }
    result.push_back(std::move(nm));
  }
  if (result.empty()) throw InputError(path, kFileField, "no triangle meshes");
  return result;
}

}  // namespace ezlift::meshes
