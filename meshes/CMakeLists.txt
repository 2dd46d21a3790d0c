# ezlift::meshes — twisted-cardioid meshing, FCL BVH world, assimp import/export.
add_library(ezlift_meshes
  src/triangle_mesh.cpp
  src/mesh_io.cpp
  src/cardioid_mesher.cpp
  src/point_in_mesh.cpp
  src/mesh_world.cpp
  src/zone_meshes.cpp
  # (helpers add their sources above this line)
)
add_library(ezlift::meshes ALIAS ezlift_meshes)
set_target_properties(ezlift_meshes PROPERTIES EXPORT_NAME meshes OUTPUT_NAME ezlift_meshes)
target_include_directories(ezlift_meshes PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ezlift_meshes PUBLIC ezlift::geometry PRIVATE fcl assimp::assimp Threads::Threads)
target_compile_options(ezlift_meshes PRIVATE ${EZLIFT_WARNINGS})
install(TARGETS ezlift_meshes EXPORT ezliftTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
