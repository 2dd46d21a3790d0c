// Mesh import/export through the real assimp library: round trips for every export format,
// per-format behaviour (multi-mesh, names), paths, and bad input. (The tube mesher:
// test_polyline_tube.cpp, in the same program.)
#include "ezlift/geometry/angle.h"
#include "ezlift/meshes/mesh_io.h"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Geometry>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include "ezlift/io/input_error.h"
#include "ezlift/meshes/triangle_mesh.h"
#include "meshes/mesh_test_shapes.h"

namespace fs = std::filesystem;
using Eigen::Vector3d;
using ezlift::InputError;
using ezlift::meshes::exportMeshes;
using ezlift::meshes::importMeshes;
using ezlift::meshes::MeshError;
using ezlift::meshes::MeshFormat;
using ezlift::meshes::meshFormatForPath;
using ezlift::meshes::NamedMesh;
using ezlift::meshes::PathGeometry;
using ezlift::meshes::signedVolume;
using ezlift::meshes::TriangleMesh;
using ezlift::meshes::tubeAroundPolyline;
using ezlift::meshes::validateClosedMesh;
using ezlift::mesh_test::helix;

using ezlift::geometry::kPi;

namespace {

// ---- test meshes (closed, outward) -----------------------------------------------------------

TriangleMesh box(const Vector3d& lo, const Vector3d& size) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.push_back(lo + Vector3d((i & 1) ? size.x() : 0.0, (i & 2) ? size.y() : 0.0,
                                       (i & 4) ? size.z() : 0.0));
  }
  // Vertex i = (x bit 0, y bit 1, z bit 2); faces counter-clockwise seen from outside.
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

TriangleMesh tetrahedron(const Vector3d& o, double s) {
  TriangleMesh m;
  m.vertices = {o, o + Vector3d(s, 0, 0), o + Vector3d(0, s, 0), o + Vector3d(0, 0, s)};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

TriangleMesh octahedron(const Vector3d& c, double r) {
  TriangleMesh m;
  m.vertices = {c + Vector3d(r, 0, 0), c + Vector3d(-r, 0, 0), c + Vector3d(0, r, 0),
                c + Vector3d(0, -r, 0), c + Vector3d(0, 0, r), c + Vector3d(0, 0, -r)};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                 {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

/// Four disjoint closed meshes with coordinates that are not exactly representable as floats.
std::vector<NamedMesh> sampleMeshes() {
  return {
      {"ez_0", box(Vector3d(10.123456789, -3.3333333333, -kPi), Vector3d(1.5, 2.25, 2 * kPi))},
      {"ez_1", tetrahedron(Vector3d(20.1, 0.7, 0.123456789), 1.234567891)},
      {"ez_2", octahedron(Vector3d(-5.55555555, 4.4444444, 1e-3), 0.987654321)},
      {"ez_3", tubeAroundPolyline(helix(Vector3d(0.3, 30.7, -1.0), 12), 0.25, 8)},
  };
}

/// All meshes merged into one, as STL and PLY store them.
TriangleMesh merged(const std::vector<NamedMesh>& meshes) {
  TriangleMesh m;
  for (const auto& nm : meshes) {
    const int offset = static_cast<int>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), nm.mesh.vertices.begin(), nm.mesh.vertices.end());
    for (auto t : nm.mesh.triangles) m.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
  return m;
}

// ---- comparison --------------------------------------------------------------------------

bool nearFloat(const Vector3d& expected, const Vector3d& actual) {
  return (expected - actual).norm() <= 1e-6 * expected.norm() + 1e-12;
}

/// Cyclic rotation with the smallest index first (keeps orientation).
std::array<int, 3> canonical(std::array<int, 3> t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

/// Same vertex and triangle counts, a one-to-one vertex correspondence within float precision,
/// and the same oriented triangles under it (vertex order and triangle order may differ).
void expectSameMesh(const TriangleMesh& expected, const TriangleMesh& actual, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(actual.vertices.size(), expected.vertices.size());
  ASSERT_EQ(actual.triangles.size(), expected.triangles.size());
  std::vector<int> to_expected(actual.vertices.size(), -1);
  std::vector<int> hits(expected.vertices.size(), 0);
  for (std::size_t i = 0; i < actual.vertices.size(); ++i) {
    double best = INFINITY;
    for (std::size_t j = 0; j < expected.vertices.size(); ++j) {
      const double d = (expected.vertices[j] - actual.vertices[i]).norm();
      if (d < best) {
        best = d;
        to_expected[i] = static_cast<int>(j);
      }
    }
    ASSERT_TRUE(nearFloat(expected.vertices[to_expected[i]], actual.vertices[i]))
        << "vertex " << i << " (" << actual.vertices[i].transpose() << ") has no match";
    ++hits[to_expected[i]];
  }
  for (std::size_t j = 0; j < hits.size(); ++j) ASSERT_EQ(hits[j], 1) << "expected vertex " << j;
  std::multiset<std::array<int, 3>> want, got;
  for (const auto& t : expected.triangles) want.insert(canonical(t));
  for (const auto& t : actual.triangles) {
    got.insert(canonical({to_expected[t[0]], to_expected[t[1]], to_expected[t[2]]}));
  }
  EXPECT_TRUE(want == got) << "triangles differ";
}

// ---- files ---------------------------------------------------------------------------------

class MeshIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = fs::path(EZLIFT_BINARY_DIR) / "test_mesh_io_tmp" / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::set<std::string> listing() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return names;
  }
  void write(const std::string& name, const std::string& content) const {
    std::ofstream(file(name), std::ios::binary) << content;
  }
  static std::string read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  fs::path dir_;
};

/// Expects `f` to throw InputError whose message names `file` and contains `reason`.
template <class F>
void expectInputError(F&& f, const std::string& file, const std::string& field, const std::string& reason) {
  try {
    f();
    ADD_FAILURE() << "no InputError for " << file;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_EQ(e.field(), field);
    EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

template <class F>
void expectMeshError(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no MeshError";
  } catch (const MeshError& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

// ---- round trips -------------------------------------------------------------------------

struct FormatCase {
  const char* ext;
  bool keeps_meshes_apart;  // and their names
  std::set<std::string> files;  // files written for "scene" + ext
};

// GoogleTest prints a parameter into the ctest name ("# GetParam() = ..."): without this, the
// struct's bytes, pointers included, so the names changed from build to build.
void PrintTo(const FormatCase& fc, std::ostream* os) { *os << fc.ext; }

class RoundTrip : public MeshIoTest, public ::testing::WithParamInterface<FormatCase> {};

TEST_P(RoundTrip, SeveralMeshes) {
  const FormatCase& fc = GetParam();
  const std::vector<NamedMesh> meshes = sampleMeshes();
  for (const auto& nm : meshes) validateClosedMesh(nm.mesh, nm.name);
  const std::string path = file(std::string("scene") + fc.ext);
  exportMeshes(path, meshes);
  EXPECT_EQ(listing(), fc.files);  // no temporary left, no .mtl beside an .obj

  const std::vector<NamedMesh> back = importMeshes(path);
  for (const auto& nm : back) EXPECT_NO_THROW(validateClosedMesh(nm.mesh, nm.name));
  if (fc.keeps_meshes_apart) {
    ASSERT_EQ(back.size(), meshes.size());
    for (std::size_t i = 0; i < meshes.size(); ++i) {
      EXPECT_EQ(back[i].name, meshes[i].name);
      expectSameMesh(meshes[i].mesh, back[i].mesh, meshes[i].name);
    }
  } else {
    // assimp's STL and PLY exporters write one solid / one mesh: everything is merged and the
    // names are lost. The totals and every vertex and triangle survive.
    ASSERT_EQ(back.size(), 1u);
    EXPECT_EQ(back[0].name, "mesh_0");
    expectSameMesh(merged(meshes), back[0].mesh, "merged");
  }
}

TEST_P(RoundTrip, OneMeshAndCaseInsensitiveExtension) {
  const FormatCase& fc = GetParam();
  std::string ext = fc.ext;
  std::transform(ext.begin(), ext.end(), ext.begin(), ::toupper);
  const std::vector<NamedMesh> meshes = {{"zone", octahedron(Vector3d(1, 2, 3), 0.5)}};
  exportMeshes(file("one" + ext), meshes);
  const auto back = importMeshes(file("one" + ext));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].name, fc.keeps_meshes_apart ? "zone" : "mesh_0");
  expectSameMesh(meshes[0].mesh, back[0].mesh, "one");
}

TEST_P(RoundTrip, OverwritesAnExistingFile) {
  const std::string path = file(std::string("scene") + GetParam().ext);
  exportMeshes(path, {{"a", box(Vector3d(0, 0, 0), Vector3d(1, 1, 1))}});
  exportMeshes(path, {{"b", tetrahedron(Vector3d(0, 0, 0), 1)}});
  const auto back = importMeshes(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].mesh.triangles.size(), 4u);
  EXPECT_EQ(listing(), GetParam().files);
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip,
                         ::testing::Values(FormatCase{".obj", true, {"scene.obj"}},
                                           FormatCase{".stl", false, {"scene.stl"}},
                                           FormatCase{".ply", false, {"scene.ply"}},
                                           FormatCase{".gltf", true, {"scene.gltf", "scene.bin"}},
                                           FormatCase{".glb", true, {"scene.glb"}}),
                         [](const auto& tp) { return std::string(tp.param.ext + 1); });

TEST_F(MeshIoTest, StlFacetNormalsPointOutwards) {
  const auto meshes = sampleMeshes();
  exportMeshes(file("n.stl"), meshes);
  const std::string data = read(file("n.stl"));
  ASSERT_GE(data.size(), 84u);
  std::uint32_t count = 0;
  std::memcpy(&count, data.data() + 80, 4);
  ASSERT_EQ(count, merged(meshes).triangles.size());
  ASSERT_EQ(data.size(), 84u + 50u * count);
  for (std::uint32_t i = 0; i < count; ++i) {
    float f[12];
    std::memcpy(f, data.data() + 84 + 50 * i, sizeof f);
    const Vector3d n(f[0], f[1], f[2]), a(f[3], f[4], f[5]), b(f[6], f[7], f[8]), c(f[9], f[10], f[11]);
    const Vector3d geometric = (b - a).cross(c - a).normalized();
    EXPECT_GT(n.dot(geometric), 0.99) << "facet " << i;
  }
}

TEST_F(MeshIoTest, FormatForPath) {
  EXPECT_EQ(meshFormatForPath("a.obj"), MeshFormat::Obj);
  EXPECT_EQ(meshFormatForPath("dir.x/A.OBJ"), MeshFormat::Obj);
  EXPECT_EQ(meshFormatForPath("a.Stl"), MeshFormat::StlBinary);
  EXPECT_EQ(meshFormatForPath("a.ply"), MeshFormat::Ply);
  EXPECT_EQ(meshFormatForPath("a.gltf"), MeshFormat::Gltf2);
  EXPECT_EQ(meshFormatForPath("/x/y/a.GLB"), MeshFormat::Glb2);
  expectInputError([] { meshFormatForPath("a.fbx"); }, "a.fbx", "--output", "unsupported extension '.fbx'");
  expectInputError([] { meshFormatForPath("noext"); }, "noext", "--output", "unsupported extension");
  expectInputError([] { meshFormatForPath("obj"); }, "obj", "--output", "unsupported extension");
}

// ---- import of files not written by exportMeshes --------------------------------------------

TEST_F(MeshIoTest, ImportTriangulatesQuadsAndFlipsInwardMeshes) {
  // A box written with quads, inward-facing (clockwise seen from outside): accepted, flipped.
  write("quads.obj",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
        "g inward_box\n"
        "f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n");
  const auto back = importMeshes(file("quads.obj"));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].name, "inward_box");
  EXPECT_EQ(back[0].mesh.vertices.size(), 8u);
  EXPECT_EQ(back[0].mesh.triangles.size(), 12u);
  EXPECT_NEAR(signedVolume(back[0].mesh), 1.0, 1e-12);
}

TEST_F(MeshIoTest, ImportsOffAndRefusesHeaderCountsBeyondTheFile) {
  // A unit cube in OFF (quads, outward): imported like any other format.
  const std::string cube =
      "OFF\n# a cube\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
      "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n";
  write("cube.off", cube);
  const auto back = importMeshes(file("cube.off"));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].mesh.triangles.size(), 12u);
  EXPECT_NEAR(signedVolume(back[0].mesh), 1.0, 1e-12);
  // assimp sizes its arrays from these counts before reading (found by fuzzing: 7.6 GB asked
  // for by a 307-byte file): counts beyond the file's size, or longer than 10 digits, are refused.
  write("huge_faces.off", "OFF\n8 1244444444444444444444444444 0\n0 0 0\n");
  expectInputError([&] { importMeshes(file("huge_faces.off")); }, file("huge_faces.off"), "<file>",
                   "malformed OFF header: the count '124444444444444444444444...'");
  write("huge_vertices.off", "OFF 4000000000 6 0\n0 0 0\n");
  expectInputError([&] { importMeshes(file("huge_vertices.off")); }, file("huge_vertices.off"), "<file>",
                   "the count '4000000000' does not fit in the file's");
  // No space after the keyword: assimp still reads the digits as the vertex count.
  write("glued.off", "OFF555555555555555\n8 12 0\n0 0 0\n");
  expectInputError([&] { importMeshes(file("glued.off")); }, file("glued.off"), "<file>", "malformed OFF header");
  // PLY: digits inside an element's name count too (assimp may read them as the count).
  write("digit_name.ply", "ply\nformat ascii 1.0\nelement 44444444444444444444vertex 8\nproperty float x\nend_header\n0\n");
  expectInputError([&] { importMeshes(file("digit_name.ply")); }, file("digit_name.ply"), "<file>",
                   "malformed PLY header: line 3");
  // Recognised by its keyword whatever the extension (assimp's fallback for unknown ones), also
  // with the count glued to it (found by fuzzing: a .xyz holding this asked for 18 GB).
  write("glued.xyz", "OFF555555555555555\n8 12 0\n0 0 0\n");
  expectInputError([&] { importMeshes(file("glued.xyz")); }, file("glued.xyz"), "<file>", "malformed OFF header");
  write("huge.mesh", "  off\n# comment\n8 99999999 0\n");
  expectInputError([&] { importMeshes(file("huge.mesh")); }, file("huge.mesh"), "<file>", "malformed OFF header");
}

TEST_F(MeshIoTest, ImportAppliesNodeTransformsAndNamesInstances) {
  // One mesh used by two nodes: moved, and mirrored (negative determinant).
  const TriangleMesh t = tetrahedron(Vector3d(0, 0, 0), 1);
  auto* mesh = new aiMesh;
  mesh->mName = aiString("tet");
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  mesh->mNumVertices = 4;
  mesh->mVertices = new aiVector3D[4];
  for (int i = 0; i < 4; ++i) {
    mesh->mVertices[i] = aiVector3D(static_cast<float>(t.vertices[i].x()),
                                    static_cast<float>(t.vertices[i].y()),
                                    static_cast<float>(t.vertices[i].z()));
  }
  mesh->mNumFaces = 4;
  mesh->mFaces = new aiFace[4];
  for (int i = 0; i < 4; ++i) {
    mesh->mFaces[i].mNumIndices = 3;
    mesh->mFaces[i].mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) mesh->mFaces[i].mIndices[k] = static_cast<unsigned>(t.triangles[i][k]);
  }
  aiScene scene;
  scene.mFlags = AI_SCENE_FLAGS_NON_VERBOSE_FORMAT;
  scene.mNumMaterials = 1;
  scene.mMaterials = new aiMaterial*[1]{new aiMaterial};
  scene.mNumMeshes = 1;
  scene.mMeshes = new aiMesh*[1]{mesh};
  scene.mRootNode = new aiNode("root");
  scene.mRootNode->mNumChildren = 2;
  scene.mRootNode->mChildren = new aiNode*[2];
  for (int i = 0; i < 2; ++i) {
    auto* node = new aiNode(i == 0 ? "moved" : "mirrored");
    node->mParent = scene.mRootNode;
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1]{0};
    aiMatrix4x4::Translation(aiVector3D(5.0f * static_cast<float>(i + 1), 0, 0), node->mTransformation);
    if (i == 1) node->mTransformation.a1 = -1.0f;  // mirror x
    scene.mRootNode->mChildren[i] = node;
  }
  Assimp::Exporter exporter;
  ASSERT_EQ(exporter.Export(&scene, "glb2", file("inst.glb")), AI_SUCCESS) << exporter.GetErrorString();

  const auto back = importMeshes(file("inst.glb"));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].name, "tet");
  EXPECT_EQ(back[1].name, "tet#1");
  TriangleMesh moved = t, mirrored = t;
  for (auto& v : moved.vertices) v.x() += 5.0;
  for (auto& v : mirrored.vertices) v.x() = 10.0 - v.x();
  for (auto& tri : mirrored.triangles) std::swap(tri[1], tri[2]);
  expectSameMesh(moved, back[0].mesh, "moved");
  expectSameMesh(mirrored, back[1].mesh, "mirrored");
}

// ---- bad meshes on import ------------------------------------------------------------------

const char* const kBoxVertices =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n";

/// The box() triangles as OBJ faces (1-based), optionally dropping or flipping one.
std::string boxFaces(int drop = -1, int flip = -1) {
  const TriangleMesh b = box(Vector3d(0, 0, 0), Vector3d(1, 1, 1));
  std::string s;
  for (int i = 0; i < static_cast<int>(b.triangles.size()); ++i) {
    auto t = b.triangles[i];
    if (i == drop) continue;
    if (i == flip) std::swap(t[1], t[2]);
    s += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
         std::to_string(t[2] + 1) + "\n";
  }
  return s;
}

TEST_F(MeshIoTest, ImportRejectsOpenMesh) {
  write("open.obj", std::string(kBoxVertices) + "g good\n" + boxFaces() + "g open_box\n" +
                        "v 5 0 0\nv 6 0 0\nv 5 1 0\nv 6 1 0\nv 5 0 1\nv 6 0 1\nv 5 1 1\nv 6 1 1\n" +
                        [] {
                          // The same box moved to x = 5 (vertices 9–16), one triangle missing.
                          std::string s;
                          const TriangleMesh b = box(Vector3d(0, 0, 0), Vector3d(1, 1, 1));
                          for (int i = 1; i < 12; ++i) {
                            s += "f " + std::to_string(b.triangles[i][0] + 9) + " " +
                                 std::to_string(b.triangles[i][1] + 9) + " " +
                                 std::to_string(b.triangles[i][2] + 9) + "\n";
                          }
                          return s;
                        }());
  expectMeshError([&] { importMeshes(file("open.obj")); },
                  {file("open.obj"), "mesh 'open_box'", "not watertight"});
}

TEST_F(MeshIoTest, ImportRejectsInconsistentOrientation) {
  write("flip.obj", std::string(kBoxVertices) + "g twisted_box\n" + boxFaces(-1, 4));
  expectMeshError([&] { importMeshes(file("flip.obj")); },
                  {file("flip.obj"), "mesh 'twisted_box'", "inconsistent orientation"});
}

TEST_F(MeshIoTest, ImportRejectsDegenerateTriangle) {
  // Tetrahedron A B C D (OBJ vertices 1-4) whose face A-C-B is split at the midpoint M (vertex 5)
  // of edge A-B into A-C-M and M-C-B; the zero-area sliver A-M-B pairs the half-edges A→M, M→B
  // and B→A: watertight and consistently oriented, but degenerate.
  write("sliver.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 0.5 0 0\n"
        "g sliver\n"
        "f 1 3 5\nf 5 3 2\nf 1 5 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  expectMeshError([&] { importMeshes(file("sliver.obj")); },
                  {file("sliver.obj"), "mesh 'sliver'", "degenerate"});
}

TEST_F(MeshIoTest, ImportRejectsBadFiles) {
  expectInputError([&] { importMeshes(file("missing.obj")); }, file("missing.obj"), "<file>", "no such file");
  fs::create_directory(dir_ / "adir.obj");
  expectInputError([&] { importMeshes(file("adir.obj")); }, file("adir.obj"), "<file>", "is a directory");
  write("empty.obj", "");
  expectInputError([&] { importMeshes(file("empty.obj")); }, file("empty.obj"), "<file>", "empty file");
  std::string garbage;
  for (int i = 0; i < 3000; ++i) garbage.push_back(static_cast<char>((i * 7919 + 13) % 256));
  for (const char* name : {"garbage.stl", "garbage.ply", "garbage.xyz"}) {
    write(name, garbage);
    expectInputError([&] { importMeshes(file(name)); }, file(name), "<file>", "cannot parse");
  }
  // Two readers claim .gltf and .glb (glTF 1 and 2); when neither recognises the file, assimp
  // would try every reader it has (found by fuzzing: a .glb holding an OFF header with a
  // 15-digit count went to the OFF reader, which asked for 18 GB). Refused before that.
  for (const char* name : {"garbage.glb", "garbage.gltf"}) {
    write(name, garbage);
    expectInputError([&] { importMeshes(file(name)); }, file(name), "<file>", "none of the readers of");
  }
  // The fuzzer's file itself: its glued OFF count is refused first (any extension).
  write("off_inside.glb", "\nOFF555555555555555\n8 12 0\n0 0 0\n1 0 0\n");
  expectInputError([&] { importMeshes(file("off_inside.glb")); }, file("off_inside.glb"), "<file>",
                   "malformed OFF header: the count '555555555555555'");
  write("text.obj", "hello world\nthis is not a mesh\n");
  expectInputError([&] { importMeshes(file("text.obj")); }, file("text.obj"), "<file>", "cannot parse");
  write("lines.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nl 1 2 3\n");
  expectInputError([&] { importMeshes(file("lines.obj")); }, file("lines.obj"), "<file>", "no triangle meshes");
}

// ---- bad exports ---------------------------------------------------------------------------

TEST_F(MeshIoTest, ExportRejectsBadLocations) {
  const std::vector<NamedMesh> meshes = {{"ez_0", box(Vector3d(0, 0, 0), Vector3d(1, 1, 1))}};
  expectInputError([&] { exportMeshes(file("x.fbx"), meshes); }, file("x.fbx"), "--output", "unsupported extension");
  const std::string missing = file("no/such/dir/x.obj");
  expectInputError([&] { exportMeshes(missing, meshes); }, missing, "--output", "does not exist");
  write("plain", "x");
  const std::string under_file = file("plain/x.obj");
  expectInputError([&] { exportMeshes(under_file, meshes); }, under_file, "--output", "is not a directory");
  fs::create_directory(dir_ / "d.obj");
  expectInputError([&] { exportMeshes(file("d.obj"), meshes); }, file("d.obj"), "--output", "is a directory");
  EXPECT_EQ(listing(), (std::set<std::string>{"plain", "d.obj"}));
  EXPECT_TRUE(fs::is_empty(dir_ / "d.obj"));
  expectInputError([&] { exportMeshes("/proc/ezlift_test_mesh_io.obj", meshes); },
                   "/proc/ezlift_test_mesh_io.obj", "--output", "cannot create a file in /proc");
  EXPECT_FALSE(fs::exists("/proc/ezlift_test_mesh_io.obj"));
  // The rule of every text output (io::checkOutputFile): nothing new under /dev.
  expectInputError([&] { exportMeshes("/dev/ezlift_test_mesh_io.obj", meshes); },
                   "/dev/ezlift_test_mesh_io.obj", "--output", "cannot create a file in /dev");
  EXPECT_FALSE(fs::exists("/dev/ezlift_test_mesh_io.obj"));
}

// A FIFO is written in place (its reader gets the mesh), never replaced by a regular file; a
// .gltf, which needs a .bin beside it, cannot go there.
TEST_F(MeshIoTest, ExportToAFifoWritesInPlace) {
  const std::vector<NamedMesh> meshes = {{"ez_0", box(Vector3d(0, 0, 0), Vector3d(1, 1, 1))}};
  const std::string fifo = file("pipe.obj");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] {
    std::ifstream in(fifo, std::ios::binary);
    received.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  });
  // The writer's open fails without a reader: retry until the reader has opened its end.
  bool written = false;
  for (int attempt = 0; attempt < 500 && !written; ++attempt) {
    try {
      exportMeshes(fifo, meshes);
      written = true;
    } catch (const InputError&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  if (!written) {  // unblock the reader
    std::ofstream unblock(fifo);
  }
  reader.join();
  ASSERT_TRUE(written);
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_NE(received.find("\nv "), std::string::npos);
  EXPECT_NE(received.find("f "), std::string::npos);
  const std::string gltf = file("pipe.gltf");
  ASSERT_EQ(::mkfifo(gltf.c_str(), 0600), 0);
  expectInputError([&] { exportMeshes(gltf, meshes); }, gltf, "--output", ".glb");
  EXPECT_TRUE(fs::is_fifo(gltf));
}

TEST_F(MeshIoTest, ExportRejectsInvalidMeshesAndLeavesNothing) {
  write("keep.obj", "previous content");
  const TriangleMesh good = box(Vector3d(0, 0, 0), Vector3d(1, 1, 1));
  TriangleMesh open = good;
  open.triangles.pop_back();
  for (const char* name : {"keep.obj", "new.glb", "new.stl"}) {
    expectMeshError([&] { exportMeshes(file(name), {{"a", good}, {"empty", TriangleMesh{}}}); },
                    {"mesh 'empty'", "empty mesh"});
    expectMeshError([&] { exportMeshes(file(name), {{"a", good}, {"open", open}}); },
                    {"mesh 'open'", "not watertight"});
    expectMeshError([&] { exportMeshes(file(name), {}); }, {"nothing to export"});
    TriangleMesh huge = good;
    for (auto& v : huge.vertices) v *= 1e39;  // > FLT_MAX
    expectMeshError([&] { exportMeshes(file(name), {{"huge", huge}}); }, {"mesh 'huge'", "float range"});
    // Distinct in double, identical in float: degenerate once written.
    TriangleMesh thin = tetrahedron(Vector3d(1e6, 0, 0), 1e-9);
    expectMeshError([&] { exportMeshes(file(name), {{"thin", thin}}); },
                    {"mesh 'thin'", "rounding to float"});
    expectMeshError([&] { exportMeshes(file(name), {{"path", good}}, PathGeometry{{Vector3d(0, 0, 0), Vector3d(1, 0, 0)}, 0}); },
                    {"mesh 'path'", "reserved"});
    expectMeshError([&] { exportMeshes(file(name), {{"a", good}}, PathGeometry{{Vector3d(0, 0, 0)}, 0}); },
                    {"mesh 'path'", "two distinct points"});
    expectMeshError([&] { exportMeshes(file(name), {{"a", good}}, PathGeometry{{Vector3d(0, 0, 0), Vector3d(1, 0, 0)}, -1}); },
                    {"mesh 'path'", "radius"});
  }
  EXPECT_EQ(listing(), std::set<std::string>{"keep.obj"});
  EXPECT_EQ(read(file("keep.obj")), "previous content");
}

TEST_F(MeshIoTest, FailedWriteLeavesNoFileAndNoTemporary) {
  // The .gltf's side file cannot be renamed into place (a directory is in the way): the export
  // fails after assimp wrote into the temporary directory; the previous .gltf is untouched and
  // the temporary directory is gone.
  write("scene.gltf", "previous content");
  fs::create_directory(dir_ / "scene.bin");
  fs::create_directory(dir_ / "scene.bin" / "occupied");
  expectInputError([&] { exportMeshes(file("scene.gltf"), sampleMeshes()); }, file("scene.gltf"),
                   "--output", "cannot write '" + file("scene.bin") + "'");
  EXPECT_EQ(listing(), (std::set<std::string>{"scene.gltf", "scene.bin"}));
  EXPECT_EQ(read(file("scene.gltf")), "previous content");
  EXPECT_TRUE(fs::is_directory(dir_ / "scene.bin" / "occupied"));
}

// ---- paths ---------------------------------------------------------------------------------

/// Raw assimp view of a file (no post-processing): mesh name → (primitive types, faces).
std::map<std::string, std::pair<unsigned, unsigned>> rawMeshes(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  EXPECT_NE(scene, nullptr) << importer.GetErrorString();
  std::map<std::string, std::pair<unsigned, unsigned>> out;
  if (scene == nullptr) return out;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    out[scene->mMeshes[i]->mName.C_Str()] = {scene->mMeshes[i]->mPrimitiveTypes, scene->mMeshes[i]->mNumFaces};
  }
  return out;
}

TEST_F(MeshIoTest, PathAsPolyline) {
  const auto meshes = sampleMeshes();
  const std::vector<Vector3d> pts = helix(Vector3d(50, 50, 0), 20);
  for (const char* ext : {".obj", ".gltf", ".glb"}) {
    SCOPED_TRACE(ext);
    const std::string path = file(std::string("line") + ext);
    exportMeshes(path, meshes, PathGeometry{pts, 0.0});
    const auto raw = rawMeshes(path);
    ASSERT_EQ(raw.count("path"), 1u);
    EXPECT_EQ(raw.at("path").first, static_cast<unsigned>(aiPrimitiveType_LINE));
    EXPECT_EQ(raw.at("path").second, pts.size() - 1);
    // The polyline is not an obstacle.
    const auto back = importMeshes(path);
    ASSERT_EQ(back.size(), meshes.size());
    for (std::size_t i = 0; i < meshes.size(); ++i) expectSameMesh(meshes[i].mesh, back[i].mesh, meshes[i].name);
  }
  // No lines in STL/PLY: a thin tube (8 sides), merged with everything else.
  for (const char* ext : {".stl", ".ply"}) {
    SCOPED_TRACE(ext);
    const std::string path = file(std::string("line") + ext);
    exportMeshes(path, meshes, PathGeometry{pts, 0.0});
    const auto back = importMeshes(path);
    ASSERT_EQ(back.size(), 1u);
    const TriangleMesh all = merged(meshes);
    EXPECT_EQ(back[0].mesh.vertices.size(), all.vertices.size() + pts.size() * 8 + 2);
    EXPECT_EQ(back[0].mesh.triangles.size(), all.triangles.size() + 16 * (pts.size() - 1) + 16);
  }
}

TEST_F(MeshIoTest, PathAsTube) {
  const auto meshes = sampleMeshes();
  const std::vector<Vector3d> pts = helix(Vector3d(50, 50, 0), 20);
  const TriangleMesh tube = tubeAroundPolyline(pts, 0.1);
  for (const char* ext : {".obj", ".gltf", ".glb"}) {
    SCOPED_TRACE(ext);
    const std::string path = file(std::string("tube") + ext);
    exportMeshes(path, meshes, PathGeometry{pts, 0.1});
    const auto raw = rawMeshes(path);
    ASSERT_EQ(raw.count("path"), 1u);
    EXPECT_EQ(raw.at("path").first, static_cast<unsigned>(aiPrimitiveType_TRIANGLE));
    EXPECT_EQ(raw.at("path").second, tube.triangles.size());
    const auto back = importMeshes(path);  // the tube named "path" is skipped
    ASSERT_EQ(back.size(), meshes.size());
    for (std::size_t i = 0; i < meshes.size(); ++i) EXPECT_EQ(back[i].name, meshes[i].name);
  }
  for (const char* ext : {".stl", ".ply"}) {
    SCOPED_TRACE(ext);
    const std::string path = file(std::string("tube") + ext);
    exportMeshes(path, meshes, PathGeometry{pts, 0.1});
    const auto back = importMeshes(path);
    ASSERT_EQ(back.size(), 1u);
    std::vector<NamedMesh> all = meshes;
    all.push_back({"path", tube});
    expectSameMesh(merged(all), back[0].mesh, "merged with tube");
  }
  // A path alone is a valid export.
  exportMeshes(file("only_path.glb"), {}, PathGeometry{pts, 0.0});
  EXPECT_EQ(rawMeshes(file("only_path.glb")).count("path"), 1u);
}

}  // namespace
