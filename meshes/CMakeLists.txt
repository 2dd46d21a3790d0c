# ezlift::meshes — twisted-cardioid meshing, FCL BVH world, assimp import/export.
ezlift_add_module(meshes
  src/triangle_mesh.cpp
  src/mesh_export.cpp
  src/mesh_import.cpp
  src/mesh_input_guards.cpp
  src/ply_input_guard.cpp
  src/polyline_tube.cpp
  src/cardioid_mesher.cpp
  src/point_in_mesh.cpp
  src/mesh_world.cpp
  src/capsule_mesh_query.cpp
  src/compact_obb_tree.cpp
  src/footprint_grid.cpp
  src/zone_meshes.cpp
  src/checker_factory.cpp
)
target_link_libraries(ezlift_meshes PUBLIC ezlift::geometry PRIVATE fcl assimp::assimp Threads::Threads)
# Precompiled headers (build speed only; see the top-level CMakeLists.txt).
target_precompile_headers(ezlift_meshes PRIVATE
  <algorithm> <cmath> <limits> <memory> <stdexcept> <string> <vector>
  <Eigen/Core> <Eigen/Geometry> <fcl/geometry/bvh/BVH_model.h> <fcl/math/bv/OBB.h>)
