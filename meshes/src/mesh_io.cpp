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
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "ezlift/io/input_error.h"
#include "ezlift/geometry/termination_cleanup.h"
#include "ezlift/io/atomic_file.h"
#include "ezlift/io/text_file.h"

namespace ezlift::meshes {

namespace fs = std::filesystem;

namespace {

constexpr const char* kOutputField = "--output";
constexpr const char* kFileField = "<file>";
/// The most bytes read from a pipe or device given as a mesh file.
constexpr std::size_t kMaxStreamedMeshBytes = std::size_t{1} << 30;
constexpr double kPi = 3.14159265358979323846;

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

std::string oneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

std::string errnoText(int err) { return std::error_code(err, std::generic_category()).message(); }

/// Checks the points are finite and drops consecutive near-duplicates (closer than 1e-12 × the
/// polyline's extent); throws MeshError naming `what` unless two distinct points remain.
std::vector<Eigen::Vector3d> dropDuplicatePoints(const std::vector<Eigen::Vector3d>& points,
                                                 const std::string& what) {
  for (const auto& p : points) {
    if (!p.allFinite()) throw MeshError("mesh '" + what + "': non-finite point");
  }
  double extent = 0.0;
  for (const auto& p : points) extent = std::max(extent, (p - points.front()).norm());
  const double tol = 1e-12 * extent;
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : points) {
    if (out.empty() || (p - out.back()).norm() > tol) out.push_back(p);
  }
  if (out.size() < 2 || extent == 0.0) {
    throw MeshError("mesh '" + what + "': a polyline needs at least two distinct points");
  }
  return out;
}

/// Any unit vector perpendicular to unit n.
Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& n) {
  Eigen::Index axis = 0;
  n.cwiseAbs().minCoeff(&axis);
  return n.cross(Eigen::Vector3d::Unit(axis)).normalized();
}

/// u turned by the minimal rotation that takes the direction of a to that of b (a, b non-zero):
/// what Eigen::Quaterniond::FromTwoVectors(a, b) * u computes, written out because that
/// function instantiates a JacobiSVD (for the half-turn case) that took ~24 CPU-s of this
/// file's compilation under the sanitizers and ~12 s under g++ (docs/ci_time.md). For a and b
/// (nearly) opposite, the half turn is about anyPerpendicular(a) instead of the SVD's axis.
Eigen::Vector3d rotateMinimally(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                const Eigen::Vector3d& u) {
  const Eigen::Vector3d v0 = a.normalized();
  const Eigen::Vector3d v1 = b.normalized();
  const double c = v1.dot(v0);
  Eigen::Vector3d q_vec;  // the rotation's unit quaternion (q_w, q_vec)
  double q_w = 0.0;
  if (c < -1.0 + 1e-12) {  // Eigen's dummy_precision<double>()
    const double w2 = (1.0 + std::max(c, -1.0)) * 0.5;
    q_w = std::sqrt(w2);
    q_vec = anyPerpendicular(v0) * std::sqrt(1.0 - w2);
  } else {
    const double s = std::sqrt((1.0 + c) * 2.0);
    q_vec = v0.cross(v1) * (1.0 / s);
    q_w = s * 0.5;
  }
  // Eigen's quaternion-vector product.
  Eigen::Vector3d uv = q_vec.cross(u);
  uv += uv;
  return u + q_w * uv + q_vec.cross(uv);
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

/// Removes a temporary directory and everything in it unless released.
class TempDirGuard {
 public:
  explicit TempDirGuard(fs::path dir) : dir_(std::move(dir)) {}
  TempDirGuard(const TempDirGuard&) = delete;
  TempDirGuard& operator=(const TempDirGuard&) = delete;
  ~TempDirGuard() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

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

// ---- public API ------------------------------------------------------------------------------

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

TriangleMesh tubeAroundPolyline(const std::vector<Eigen::Vector3d>& points, double radius,
                                int sides) {
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw MeshError("mesh 'tube': radius must be positive and finite");
  }
  if (sides < 3) throw MeshError("mesh 'tube': needs at least 3 sides");
  const std::vector<Eigen::Vector3d> p = dropDuplicatePoints(points, "tube");
  const std::size_t n = p.size();
  const auto s = static_cast<std::size_t>(sides);

  std::vector<Eigen::Vector3d> tangent(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) tangent[i] = (p[i + 1] - p[i]).normalized();

  TriangleMesh mesh;
  mesh.vertices.reserve(n * s + 2);
  Eigen::Vector3d normal_prev = tangent[0];
  Eigen::Vector3d u = anyPerpendicular(tangent[0]);
  for (std::size_t k = 0; k < n; ++k) {
    // Ring plane normal: the bisector of the adjacent segments (the segment itself at the ends).
    Eigen::Vector3d normal;
    Eigen::Vector3d turn = Eigen::Vector3d::Zero();  // in-plane direction of the bend
    double miter = 1.0;                              // stretch along `turn`
    if (k == 0) {
      normal = tangent.front();
    } else if (k == n - 1) {
      normal = tangent.back();
    } else {
      const Eigen::Vector3d bis = tangent[k - 1] + tangent[k];
      if (bis.norm() < 1e-6) {
        normal = tangent[k - 1];  // the polyline doubles back: no well-defined bisector
      } else {
        normal = bis.normalized();
        const Eigen::Vector3d d = tangent[k] - tangent[k - 1];
        if (d.norm() > 1e-12) {
          turn = d.normalized();
          // The joint section of two cylinders of radius r is an ellipse with semi-axis
          // r / cos(θ/2) along the bend; cap the stretch at 2 for very sharp bends.
          miter = 1.0 / std::max(normal.dot(tangent[k]), 0.5);
        }
      }
    }
    // Carry the frame along with the minimal rotation (no twist).
    u = rotateMinimally(normal_prev, normal, u);
    u = (u - u.dot(normal) * normal);
    u = u.norm() < 1e-9 ? anyPerpendicular(normal) : u.normalized();
    const Eigen::Vector3d v = normal.cross(u);
    normal_prev = normal;
    for (std::size_t j = 0; j < s; ++j) {
      const double a = 2.0 * kPi * static_cast<double>(j) / static_cast<double>(s);
      Eigen::Vector3d c = std::cos(a) * u + std::sin(a) * v;
      c += (miter - 1.0) * c.dot(turn) * turn;
      mesh.vertices.push_back(p[k] + radius * c);
    }
  }
  const int start_cap = static_cast<int>(n * s);
  const int end_cap = start_cap + 1;
  mesh.vertices.push_back(p.front());
  mesh.vertices.push_back(p.back());

  const auto idx = [s](std::size_t ring, std::size_t j) { return static_cast<int>(ring * s + j % s); };
  mesh.triangles.reserve(2 * s * (n - 1) + 2 * s);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    for (std::size_t j = 0; j < s; ++j) {
      // Rings go counter-clockwise about the direction of travel: these face outwards.
      mesh.triangles.push_back({idx(k, j), idx(k, j + 1), idx(k + 1, j + 1)});
      mesh.triangles.push_back({idx(k, j), idx(k + 1, j + 1), idx(k + 1, j)});
    }
  }
  for (std::size_t j = 0; j < s; ++j) {
    mesh.triangles.push_back({start_cap, idx(0, j + 1), idx(0, j)});
    mesh.triangles.push_back({end_cap, idx(n - 1, j), idx(n - 1, j + 1)});
  }
  validateClosedMesh(mesh, "tube");
  return mesh;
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
    throw InputError(path, kOutputField, "cannot write: " + oneLine(exporter.GetErrorString()));
  }
  if (!fs::is_regular_file(staged.stagedPath(), ec)) {
    throw InputError(path, kOutputField, "cannot write: the exporter produced no file");
  }
  staged.commit();
}

namespace {

/// The run of decimal digits starting at `begin` in `text`, read as a count the way assimp reads
/// header counts (it sizes arrays by them before reading the data): calls `fail` (which must
/// throw) unless the run has at most 10 digits and its value fits in `file_size` bytes (at
/// least one byte per element). Returns the position after the run.
template <typename Fail>
std::size_t checkCountFits(const std::string& text, std::size_t begin, std::uintmax_t file_size, Fail fail) {
  std::size_t end = begin;
  while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) ++end;
  const std::string count = text.substr(begin, end - begin);
  if (count.size() > 10 || std::stoull(count) > file_size) {
    fail("the count '" + count.substr(0, 24) + (count.size() > 24 ? "..." : "") + "' does not fit in the file's " +
         std::to_string(file_size) + " bytes");
  }
  return end;
}

/// A strict check of a PLY header before assimp sees the file. assimp 5.2's PLY reader loops
/// forever on some malformed headers (found by fuzzing: an "element" line with a non-numeric
/// count), so a file that starts with "ply" must have a well-formed header: "ply", one "format"
/// line, "comment"/"obj_info" lines, "element NAME COUNT" lines each followed by "property TYPE
/// NAME" or "property list TYPE TYPE NAME" lines, and "end_header", all printable ASCII; and the
/// element counts must fit in the file (at least one byte per element). Throws InputError.
void checkPlyHeader(const std::string& path, const std::string& head, std::uintmax_t file_size) {
  const auto bad = [&](const std::string& why) { throw InputError(path, kFileField, "malformed PLY header: " + why); };
  static const char* const kTypes[] = {"char",  "uchar",  "short",  "ushort",  "int",     "uint",
                                       "float", "double", "int8",   "uint8",   "int16",   "uint16",
                                       "int32", "uint32", "float32", "float64"};
  const auto is_type = [](const std::string& t) {
    return std::any_of(std::begin(kTypes), std::end(kTypes), [&](const char* k) { return t == k; });
  };
  std::size_t pos = 0;
  int line_no = 0;
  bool have_format = false, have_element = false;
  std::uintmax_t elements = 0;
  for (;;) {
    const std::size_t nl = head.find('\n', pos);
    if (nl == std::string::npos) bad("no end_header within the first " + std::to_string(head.size()) + " bytes");
    std::string line = head.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    for (const char c : line) {
      if (!(c == '\t' || (c >= 32 && c < 127))) bad("line " + std::to_string(line_no) + " has a non-printable byte");
    }
    std::vector<std::string> tok;
    for (std::size_t i = 0; i < line.size();) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
      if (j > i) tok.push_back(line.substr(i, j - i));
      i = j;
    }
    const std::string where = "line " + std::to_string(line_no) + " ('" + line.substr(0, 40) + "')";
    if (line_no == 1) {
      if (tok.size() != 1 || tok[0] != "ply") bad("the first line must be 'ply'");
      continue;
    }
    if (tok.empty()) bad(where + " is empty");
    const std::string& key = tok[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (have_format || tok.size() != 3 ||
          (tok[1] != "ascii" && tok[1] != "binary_little_endian" && tok[1] != "binary_big_endian") || tok[2] != "1.0") {
        bad(where + ": expected one 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      }
      have_format = true;
    } else if (key == "element") {
      if (tok.size() != 3 || tok[2].empty() || tok[2].size() > 12 ||
          tok[2].find_first_not_of("0123456789") != std::string::npos) {
        bad(where + ": expected 'element NAME COUNT'");
      }
      // assimp may read digits inside the name as the count (found by fuzzing: the name
      // "4444…4444vertex" made it ask for 11 GB): every run of digits on the line must fit too.
      for (std::size_t i = 0; i < line.size();) {
        if (!std::isdigit(static_cast<unsigned char>(line[i]))) {
          ++i;
          continue;
        }
        i = checkCountFits(line, i, file_size, [&](const std::string& why) { bad(where + ": " + why); });
      }
      elements += std::stoull(tok[2]);
      have_element = true;
    } else if (key == "property") {
      const bool ok = have_element && ((tok.size() == 3 && is_type(tok[1])) ||
                                       (tok.size() == 5 && tok[1] == "list" && is_type(tok[2]) && is_type(tok[3])));
      if (!ok) bad(where + ": expected 'property TYPE NAME' or 'property list TYPE TYPE NAME' after an element");
    } else if (key == "end_header") {
      if (tok.size() != 1) bad(where + ": extra tokens after end_header");
      break;
    } else {
      bad(where + ": unknown keyword '" + key.substr(0, 20) + "'");
    }
  }
  if (!have_format) bad("no format line");
  if (elements > file_size) {
    bad("the header declares " + std::to_string(elements) + " elements but the file has only " +
        std::to_string(file_size) + " bytes");
  }
}

/// A check of an OFF header before assimp sees the file. assimp 5.2's OFF reader sizes its
/// arrays from the header's vertex and face counts (parsed as 32-bit unsigned, wrapping on
/// overflow) before reading any of them: a 307-byte file declaring a 46-digit face count made it
/// ask for 7.6 GB, and "OFF555555555555555" (no space after the keyword) 18 GB (both found by
/// fuzzing). So, not relying on how assimp splits tokens: the first three runs of decimal digits
/// outside '#' comments (the counts, or a digit of a keyword such as "4OFF" and two counts) must
/// each be at most 10 digits and fit in the file (at least one byte per vertex or face).
/// Throws InputError.
void checkOffHeader(const std::string& path, const std::string& head, std::uintmax_t file_size) {
  std::size_t pos = 0;
  bool line_start = true;
  for (int run = 0; run < 3 && pos < head.size();) {
    const char c = head[pos];
    if (line_start && c == '#') {  // a comment line
      while (pos < head.size() && head[pos] != '\n') ++pos;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      line_start = line_start || c == '\n';
      ++pos;
      continue;
    }
    line_start = false;
    if (!std::isdigit(static_cast<unsigned char>(c))) {
      ++pos;
      continue;
    }
    pos = checkCountFits(head, pos, file_size, [&](const std::string& why) {
      throw InputError(path, kFileField, "malformed OFF header: " + why);
    });
    ++run;
  }
}

/// A binary glTF (GLB) container's lengths checked against the file before assimp sees it:
/// assimp 5.2 allocates a chunk's declared length before reading it, so a 4 KB file declaring a
/// 1.9 GB JSON chunk took 1.8 GB of memory (found by fuzzing). The 12-byte header's total
/// length and every 8-byte chunk header's length must fit in the file. Throws InputError.
void checkGlbHeader(const std::string& path, std::uintmax_t file_size) {
  const auto bad = [&](const std::string& why) { throw InputError(path, kFileField, "malformed GLB: " + why); };
  std::ifstream in(path, std::ios::binary);
  const auto u32 = [&](std::uint64_t offset, std::uint32_t* out) {
    unsigned char b[4];
    in.seekg(static_cast<std::streamoff>(offset));
    if (!in.read(reinterpret_cast<char*>(b), 4)) return false;
    *out = static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
           static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
    return true;
  };
  std::uint32_t total = 0;
  if (file_size < 12 || !u32(8, &total)) bad("shorter than its 12-byte header");
  if (total > file_size) {
    bad("declares " + std::to_string(total) + " bytes, the file has " + std::to_string(file_size));
  }
  std::uint32_t version = 0;
  (void)u32(4, &version);
  if (version == 1) {  // glTF 1.0 binary: a 20-byte header whose content length follows the total
    std::uint32_t content = 0;
    if (total < 20 || !u32(12, &content) || content > total - 20) bad("content length past the end of the file");
    return;
  }
  for (std::uint64_t pos = 12; pos + 8 <= total;) {
    std::uint32_t length = 0;
    if (!u32(pos, &length)) bad("truncated chunk header at byte " + std::to_string(pos));
    if (length > total - pos - 8) {
      bad("chunk at byte " + std::to_string(pos) + " declares " + std::to_string(length) + " bytes, past the end of the file");
    }
    pos += 8 + static_cast<std::uint64_t>(length);
  }
}

bool endsWithOffExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".off";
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
    if (magic == "ply") checkPlyHeader(path, head, fs::file_size(path, ec));
    // assimp picks its OFF reader by the extension, or by an "off" keyword when the extension
    // is unknown: check both.
    std::string first;
    for (std::size_t i = head.find_first_not_of(" \t\r\n"); i < head.size() && !std::isspace(static_cast<unsigned char>(head[i])); ++i) {
      first += static_cast<char>(std::toupper(static_cast<unsigned char>(head[i])));
    }
    if (endsWithOffExtension(path) || (first.size() >= 3 && first.compare(first.size() - 3, 3, "OFF") == 0)) {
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
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (scene == nullptr) {
    throw InputError(path, kFileField, "cannot parse: " + oneLine(importer.GetErrorString()));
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
    throw InputError(path, kFileField, "cannot process: " + oneLine(importer.GetErrorString()));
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
