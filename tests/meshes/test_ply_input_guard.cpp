// PLY files checked before assimp reads them (meshes/src/ply_input_guard.cpp), through the public
// importMeshes and the real assimp: well-formed files in every PLY variant import, and each
// malformed count assimp would allocate by is refused with the line or byte at fault.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ezlift/io/input_error.h"
#include "ezlift/meshes/mesh_io.h"

namespace {

namespace fs = std::filesystem;
using ezlift::InputError;
using ezlift::meshes::importMeshes;

/// A unit cube's 8 vertices, one per line, and its 12 outward triangles as "3 a b c" lines.
const char* const kCubeVertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n";
const char* const kCubeFaces =
    "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n";
const int kCubeTriangles[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                                   {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};

std::string asciiHeader(const std::string& face_property = "property list uchar int vertex_indices") {
  return "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 12\n" + face_property + "\nend_header\n";
}

class PlyInputGuard : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(EZLIFT_BINARY_DIR) / "test_ply_input_guard_tmp" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string write(const std::string& name, const std::string& content) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }
  /// Imports `content` as a file and expects a unit cube of 12 triangles.
  void expectCube(const std::string& name, const std::string& content) const {
    const std::string path = write(name, content);
    try {
      const auto meshes = importMeshes(path);
      ASSERT_EQ(meshes.size(), 1u) << name;
      EXPECT_EQ(meshes[0].mesh.triangles.size(), 12u) << name;
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": " << e.what();
    }
  }
  /// Imports `content` as a file and expects an InputError naming it, "<file>" and `reason`.
  void expectRefused(const std::string& name, const std::string& content, const std::string& reason) const {
    const std::string path = write(name, content);
    try {
      importMeshes(path);
      ADD_FAILURE() << "no InputError for " << name;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.field(), "<file>");
      EXPECT_NE(e.reason().find(reason), std::string::npos) << name << ": " << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  }
  fs::path dir_;
};

template <typename T>
void put(std::string* out, T value, bool big_endian) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T); ++i) out->push_back(static_cast<char>(b[big_endian ? sizeof(T) - 1 - i : i]));
}

/// A binary cube (host is little-endian, as every machine ezlift builds on) whose faces use
/// `count` as the list count type; `face_count(i)` gives face i's count value.
template <typename Count>
std::string binaryCube(bool big_endian, const std::string& count_type, Count (*face_count)(int)) {
  std::string s = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\ncomment written by a test\nelement vertex 8\nproperty float x\nproperty float y\n"
                  "property float z\nelement face 12\nproperty list " + count_type + " int vertex_indices\nend_header\n";
  for (int v = 0; v < 8; ++v) {
    put<float>(&s, static_cast<float>(v == 1 || v == 2 || v == 5 || v == 6), big_endian);
    put<float>(&s, static_cast<float>(v == 2 || v == 3 || v == 6 || v == 7), big_endian);
    put<float>(&s, static_cast<float>(v >= 4), big_endian);
  }
  for (int f = 0; f < 12; ++f) {
    put<Count>(&s, face_count(f), big_endian);
    for (int k = 0; k < 3; ++k) put<std::int32_t>(&s, kCubeTriangles[f][k], big_endian);
  }
  return s;
}

std::uint8_t three8(int) { return 3; }
std::uint32_t three32(int) { return 3; }
std::uint32_t huge32AtFace5(int f) { return f == 5 ? 4000000000u : 3u; }
std::int32_t negativeAtFace0(int f) { return f == 0 ? -1 : 3; }

}  // namespace

TEST_F(PlyInputGuard, WellFormedFilesImport) {
  expectCube("plain.ply", asciiHeader() + kCubeVertices + kCubeFaces);
  // Windows line ends, tabs, values in every real notation, extra trailing values (assimp reads
  // past none of them), comments and obj_info between elements, and anything after the last face.
  std::string crlf;
  for (const char c : asciiHeader() + kCubeVertices + kCubeFaces) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  expectCube("crlf.ply", crlf);
  expectCube("notation.ply",
             "ply\nformat ascii 1.0\ncomment made by hand\nobj_info none\nelement vertex 8\nproperty float x\n"
             "property double y\nproperty float z\ncomment faces follow\nelement face 12\n"
             "property list uchar int vertex_indices\nend_header\n"
             "0.0 0 -0\n1. 0e0 0\n+1 1E+0 0\n.0e1 1,0 0\n0\t0\t1\n1e0 -.0 1.0\n1 1 1 99 extra\n0 1 1\n" +
                 std::string(kCubeFaces) + "\ntrailing text\n");
  expectCube("binary_le.ply", binaryCube<std::uint8_t>(false, "uchar", three8));
  expectCube("binary_be.ply", binaryCube<std::uint8_t>(true, "uchar", three8));
  expectCube("binary_uint_counts.ply", binaryCube<std::uint32_t>(false, "uint", three32));
  expectCube("binary_int_counts_be.ply", binaryCube<std::int32_t>(true, "int32", [](int) { return std::int32_t{3}; }));
}

TEST_F(PlyInputGuard, AsciiListCountsMustCountTheValuesOnTheirLine) {
  // The fuzzer's finding: assimp read this 33-digit count as a 32-bit unsigned (wrapped to ~4.6e8)
  // and resized the list to it before reading its values: 3.7 GB for a 565-byte file.
  std::string faces = kCubeFaces;
  faces.replace(0, 1, "444444444444444444444444444444444");
  expectRefused("wrapped_count.ply", asciiHeader() + kCubeVertices + faces,
                "malformed PLY body: line 18 (face 0): the list count '444444444444444444444444...' is not a count");
  faces = kCubeFaces;
  faces.replace(faces.find("3 2 7 6"), 7, "4 2 7 6");
  expectRefused("count_past_line.ply", asciiHeader() + kCubeVertices + faces,
                "line 27 (face 9): the list count '4' is not a count of the 3 values after it");
  faces = kCubeFaces;
  faces.replace(0, 1, "3#");
  expectRefused("count_glued.ply", asciiHeader() + kCubeVertices + faces, "the list count '3#'");
  faces = kCubeFaces;
  faces.replace(0, 1, "-3");
  expectRefused("count_negative.ply", asciiHeader("property list int int vertex_indices") + kCubeVertices + faces,
                "the list count '-3'");
  // Values assimp would read only in part, or not at all.
  expectRefused("glued_value.ply", asciiHeader() + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1x\n" + kCubeFaces,
                "line 17 (vertex 7): '1x' is not a number");
  faces = kCubeFaces;
  faces.replace(faces.find("3 0 3 2"), 7, "3 0 3 2.5");
  expectRefused("float_index.ply", asciiHeader() + kCubeVertices + faces, "line 19 (face 1): '2.5' is not an integer");
  expectRefused("short_line.ply", asciiHeader() + "0 0 0\n1 0 0\n1 1\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n" + kCubeFaces,
                "line 12 (vertex 2) has fewer values than its element's properties");
  // A blank line is an instance to assimp or not depending on the line ends around it.
  expectRefused("blank_line.ply", asciiHeader() + kCubeVertices + "\n" + kCubeFaces, "line 18 (face 0) is blank");
  expectRefused("nul_byte.ply", asciiHeader() + "0 0 0\n1 0 0\n1 1" + std::string(1, '\0') + " 0\n" + kCubeFaces,
                "line 12 (vertex 2) has a non-printable byte");
  // A truncated body: assimp would parse the missing faces from its previous line's buffer.
  const std::string faces11 = std::string(kCubeFaces).substr(0, std::string(kCubeFaces).rfind("3 3 4 7"));
  expectRefused("truncated.ply", asciiHeader() + kCubeVertices + faces11, "the body ends before line 29 (face 11)");
}

TEST_F(PlyInputGuard, BinaryListCountsMustFitInTheFile) {
  expectRefused("huge_count.ply", binaryCube<std::uint32_t>(false, "uint", huge32AtFace5),
                "malformed PLY body: face 5's list count 4000000000 at byte");
  expectRefused("huge_count_be.ply", binaryCube<std::uint32_t>(true, "uint32", huge32AtFace5),
                "face 5's list count 4000000000");
  expectRefused("negative_count.ply", binaryCube<std::int32_t>(false, "int", negativeAtFace0),
                "face 0's list count at byte");
  std::string cut = binaryCube<std::uint8_t>(false, "uchar", three8);
  cut.resize(cut.size() - 5);
  expectRefused("truncated.ply", cut, "face 11");
  std::string short_vertices = binaryCube<std::uint8_t>(false, "uchar", three8);
  short_vertices.resize(short_vertices.find("end_header\n") + 11 + 40);
  expectRefused("short_vertices.ply", short_vertices, "the 8 vertex instances from byte");
}

TEST_F(PlyInputGuard, HeadersAssimpWouldReadOtherwiseAreRefused) {
  const std::string body = std::string(kCubeVertices) + kCubeFaces;
  // assimp reads instances only of the elements it knows; another element's data would be read
  // as the next element's.
  expectRefused("custom_element.ply",
                "ply\nformat ascii 1.0\nelement camera 1\nproperty float f\nelement vertex 8\nproperty float x\n"
                "property float y\nproperty float z\nelement face 12\nproperty list uchar int vertex_indices\n"
                "end_header\n1\n" + body,
                "line 3 ('element camera 1'): assimp reads no instances of an element named 'camera'");
  // assimp reads "comment" as "element": this one has 12 instances.
  expectRefused("counting_comment.ply", "ply\nformat ascii 1.0\ncomment 12 faces\n" + asciiHeader().substr(21) + body,
                "line 3 ('comment 12 faces'): assimp reads a comment as an element, and this one as having '12'");
  expectRefused("counting_comment_named.ply", "ply\nformat ascii 1.0\ncomment face 3\n" + asciiHeader().substr(21) + body,
                "having '3' instances");
  // The format is read from the second line only.
  expectRefused("late_format.ply", "ply\ncomment x\nformat ascii 1.0\n" + asciiHeader().substr(21) + body,
                "line 2 ('comment x'): the second line must be 'format");
  // A list count that is not an integer type.
  expectRefused("float_count.ply", asciiHeader("property list float int vertex_indices") + body,
                "a list's count type must be an integer type");
  // assimp ends an element's properties at a comment or obj_info: the properties after one would
  // not be the element's.
  expectRefused("property_after_comment.ply",
                "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\ncomment y follows\nproperty float y\n",
                "line 6 ('property float y'): expected 'property TYPE NAME'");
  expectRefused("property_after_obj_info.ply",
                "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nobj_info x\nproperty float y\n", "line 6");
}
