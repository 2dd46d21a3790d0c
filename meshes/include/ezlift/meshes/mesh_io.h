#pragma once
/// \file mesh_io.h
/// Mesh import and export through assimp: obstacle meshes (and optionally a path) in the
/// lifted frame (x LU, y LU, ψ rad), unscaled, one named mesh per obstacle where the format
/// allows it. Coordinates are stored as 32-bit floats (round trip exact to relative 2⁻²⁴). STL
/// and PLY merge all meshes (the path tube included) into one obstacle. Per-format table:
/// docs/file_formats.md, "Mesh files".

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

/// Export file formats (per-format behaviour: docs/file_formats.md, "Mesh files").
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
/// "ez_<index>"), plus optionally the path (named "path"), in the unscaled lifted frame. Atomic:
/// files go to a fresh temporary directory beside `path` and are renamed into place (side files
/// first), so nothing half-written is left on failure or on a termination signal
/// (termination_cleanup.h); an existing device or FIFO is written in place, as by
/// checkMeshOutput. Throws InputError(path, "--output", ...) for an unsupported extension, a
/// missing or unwritable directory, a directory as path, or a write failure; MeshError for an
/// invalid mesh (failing validateClosedMesh; coordinates beyond float range), an invalid path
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
/// (one obstacle per node instance of a mesh; node transforms applied). Point and line meshes
/// and triangle meshes named "path" are skipped. Names: the mesh's, else its node's, else
/// "mesh_<index>"; a later instance of the same mesh gets "#<k>" appended. An inward-facing
/// closed mesh is flipped; anything else failing validateClosedMesh is rejected. A pipe or
/// character device is read once (at most 1 GiB). Details (assimp post-processing):
/// docs/file_formats.md, "Mesh files".
///
/// Errors: InputError(path, "<file>", reason) for a missing file, a directory, a socket or other
/// special file, an unreadable or empty file, a parse failure (assimp's message on one line), or
/// no triangle meshes; MeshError "PATH: mesh 'NAME': reason" for a mesh that is not a valid closed
/// solid. Thread-safe: exportMeshes, tubeAroundPolyline and importMeshes may run concurrently on
/// different paths.
std::vector<NamedMesh> importMeshes(const std::string& path);

}  // namespace ezlift::meshes
