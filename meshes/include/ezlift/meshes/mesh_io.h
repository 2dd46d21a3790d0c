#pragma once
/// \file mesh_io.h
/// Mesh import and export through assimp: obstacle meshes (and optionally a path) in the
/// lifted frame (x LU, y LU, ψ rad), unscaled, one named mesh per obstacle where the format
/// allows it.
///
/// Per-format behaviour of assimp 5.2 (checked by tests/meshes/test_mesh_io.cpp):
///
/// | format | export id  | meshes kept apart | names kept | lines | notes                           |
/// |--------|------------|-------------------|------------|-------|---------------------------------|
/// | .obj   | `objnomtl` | yes (`g NAME`)    | yes        | yes   | single file, no .mtl            |
/// | .stl   | `stlb`     | no: one solid     | no         | no    | binary; all meshes merged       |
/// | .ply   | `plyb`     | no: one mesh      | no         | no    | binary little-endian; merged    |
/// | .gltf  | `gltf2`    | yes               | yes        | yes   | writes NAME.bin beside the file |
/// | .glb   | `glb2`     | yes               | yes        | yes   | single binary file              |
///
/// Coordinates are stored as 32-bit floats by every format (assimp's ai_real is float), so a
/// round trip is exact to float precision (relative error ≤ 2⁻²⁴).
///
/// STL and PLY merge all meshes (and the path tube, if any) into one: importing such a file
/// yields a single obstacle with the total vertex and triangle counts (a union of disjoint closed
/// solids is still a valid closed mesh). Don't feed an STL/PLY that carries a path back in as
/// obstacles: the path tube is indistinguishable from the obstacles there.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ezlift/meshes/triangle_mesh.h"

namespace ezlift::meshes {

/// A mesh with the name it is exported under / was imported with.
struct NamedMesh {
  std::string name;   ///< e.g. "ez_3" (zoneMeshName) or an imported mesh's name
  TriangleMesh mesh;  ///< lifted frame, unscaled
};

/// Export file formats (see the table above).
enum class MeshFormat { Obj, StlBinary, Ply, Gltf2, Glb2 };

/// Format from the file extension (.obj .stl .ply .gltf .glb, case-insensitive). Throws
/// InputError(path, "--output", "unsupported extension ...") otherwise.
MeshFormat meshFormatForPath(const std::string& path);

/// Checks, before any work, that exportMeshes could write `path`: a supported extension and
/// the output rule of every ezlift output (io::checkOutputFile: a regular file or a new
/// one in a writable directory is replaced through a temporary name, an existing device or FIFO
/// is written in place, nothing is created under /dev/ or /proc/; a .gltf, which writes a .bin
/// beside it, cannot go to a device or FIFO). Throws InputError(path, field, reason).
MeshFormat checkMeshOutput(const std::string& path, const std::string& field = "--output");

/// A path to export beside the obstacles: a polyline in the lifted frame.
struct PathGeometry {
  std::vector<Eigen::Vector3d> points;  ///< lifted-frame polyline, at least two distinct points
  /// Tube radius (lifted-frame units). 0 = a polyline: a line primitive where the format has
  /// lines (OBJ, glTF), else (STL, PLY) a thin tube of radius 10⁻³ × the diagonal of the
  /// bounding box of everything exported.
  double tube_radius = 0;
};

/// The name the path is exported under. importMeshes() skips triangle meshes of this name, and
/// exportMeshes() refuses an obstacle of this name.
inline constexpr const char* kPathMeshName = "path";

/// Writes all meshes, one named mesh (and node) per entry in order (an empty name becomes
/// "ez_<index>"), plus optionally the path (named "path"); coordinates are the unscaled lifted
/// frame. Files are first written into a fresh temporary directory beside `path` (same file
/// system) and then renamed into place, side files (the .bin of a .gltf) first, so no
/// half-written file is left on failure (or on a termination signal, see
/// geometry/termination_cleanup.h) and an existing file is replaced atomically. An existing
/// device or FIFO is written in place (never replaced), as by checkMeshOutput.
/// Throws InputError(path, "--output", ...) for an unsupported extension, a missing or
/// unwritable directory, a directory as path, or a write failure; MeshError for an invalid mesh
/// (one failing validateClosedMesh, e.g. empty; coordinates beyond float range), an invalid path
/// geometry, an obstacle named "path", or nothing to export. Nothing is written when it throws.
void exportMeshes(const std::string& path, const std::vector<NamedMesh>& meshes,
                  const std::optional<PathGeometry>& path_geometry = std::nullopt);

/// Closed, outward-oriented tube mesh around a polyline: a ring of `sides` vertices at every
/// point (in the plane bisecting the adjacent segments, frames carried along by parallel
/// transport so the tube does not twist) and a flat cap at each end. Consecutive duplicate points
/// are dropped. Meant for display: a polyline turning sharply relative to the radius gives a
/// self-intersecting tube. Throws MeshError for fewer than two distinct points, non-finite
/// points, radius ≤ 0 or sides < 3, or if the result fails validateClosedMesh.
TriangleMesh tubeAroundPolyline(const std::vector<Eigen::Vector3d>& points, double radius,
                                int sides = 8);

/// Imports every triangle mesh in a file (any format assimp reads) as obstacles, in scene order
/// (one obstacle per node instance of a mesh; node transforms are applied). assimp
/// post-processing: RemoveComponent (normals, tangents, colours, texture coordinates — so that
/// vertices split only by per-face normals, as in STL, are joined again), JoinIdenticalVertices,
/// Triangulate, SortByPType and ValidateDataStructure. Point and line meshes (e.g. an exported
/// polyline path) are not obstacles and are skipped, and so are triangle meshes named "path".
///
/// Names: the mesh's name, else its node's name, else "mesh_<index>"; a second or later
/// instance of the same mesh gets "#<k>" appended.
///
/// Orientation: a mesh that is closed and consistently oriented but inward-facing (negative
/// volume) is accepted and flipped; anything else failing validateClosedMesh is rejected.
///
/// A pipe or character device (`<(cat m.obj)`) is read once, at most 1 GiB, into a private
/// copy that is imported (by its extension if the name has one, else assimp sniffs the content).
///
/// Errors: InputError(path, "<file>", reason) for a missing file, a directory, a socket or other
/// special file, an unreadable file, an empty file, a parse failure (assimp's message on one line), or no
/// triangle meshes; MeshError "PATH: mesh 'NAME': reason" for a mesh that is not a valid closed
/// solid (not watertight, inconsistent orientation, degenerate triangle, ...).
///
/// exportMeshes, tubeAroundPolyline and importMeshes may run concurrently on different paths.
std::vector<NamedMesh> importMeshes(const std::string& path);

}  // namespace ezlift::meshes
