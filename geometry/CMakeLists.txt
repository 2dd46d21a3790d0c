# ezlift::geometry — EZ models, analytic checks, lifted-space math, Dubins, scenarios.
# Depends on Eigen and nlohmann-json only.
add_library(ezlift_geometry
  src/angle.cpp
  src/lifted_state.cpp
  src/input_error.cpp
  src/cardioid_range.cpp
  src/engagement_zone.cpp
  src/motion_piece.cpp
  src/analytic_piece_check.cpp
  src/analytic_checker.cpp
  src/control_path.cpp
  src/path_verifier.cpp
  src/text_file.cpp
  src/dubins.cpp
  src/scenario_io.cpp
  src/scenario_generator.cpp
  src/default_scenario.cpp
  # (helpers add their sources above this line)
)
add_library(ezlift::geometry ALIAS ezlift_geometry)
set_target_properties(ezlift_geometry PROPERTIES EXPORT_NAME geometry OUTPUT_NAME ezlift_geometry)
target_include_directories(ezlift_geometry PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ezlift_geometry PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(ezlift_geometry PRIVATE ${EZLIFT_WARNINGS})
install(TARGETS ezlift_geometry EXPORT ezliftTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
