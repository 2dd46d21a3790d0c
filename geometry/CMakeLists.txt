# ezlift::geometry — EZ models, analytic checks, lifted-space math, Dubins, scenarios.
# Depends on Eigen and nlohmann-json only. It also holds the I/O layer (include/ezlift/io,
# namespace ezlift::io): InputError, the strict JSON reader, the atomic writers.
ezlift_add_module(geometry
  src/angle.cpp
  src/lifted_state.cpp
  src/io/input_error.cpp
  src/io/strict_json.cpp
  src/io/text_file.cpp
  src/io/atomic_file.cpp
  src/cardioid_range.cpp
  src/bez_range.cpp
  src/table_range.cpp
  src/engagement_zone.cpp
  src/scaled_range.cpp
  src/normal_distribution.cpp
  src/path_risk.cpp
  src/motion_piece.cpp
  src/analytic_piece_check.cpp
  src/zone_state_index.cpp
  src/analytic_checker.cpp
  src/checker_kind.cpp
  src/control_path.cpp
  src/path_verifier.cpp
  src/termination_cleanup.cpp
  src/dubins_construction.cpp
  src/dubins_fixed_heading.cpp
  src/dubins_free_heading.cpp
  src/dubins_path.cpp
  src/scenario_io.cpp
  src/scenario_generator.cpp
  src/default_scenario.cpp
)
# Sanitizer builds: lighter instrumentation for the hot numeric code (top-level CMakeLists.txt):
# the Dubins solver (src/dubins*.cpp, however it is split) and the analytic checks.
file(GLOB ezlift_dubins_sources RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS src/dubins*.cpp)
ezlift_hot_numeric_sources(${ezlift_dubins_sources} src/analytic_piece_check.cpp src/analytic_checker.cpp
                           src/zone_state_index.cpp)
target_link_libraries(ezlift_geometry PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
# Precompiled headers (build speed only; see the top-level CMakeLists.txt).
target_precompile_headers(ezlift_geometry PRIVATE
  <algorithm> <cmath> <limits> <memory> <stdexcept> <string> <utility> <vector>
  <Eigen/Core> <nlohmann/json.hpp>)
