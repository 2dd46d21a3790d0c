# The ezlift command line: a thin layer over the libraries. CLI11 is slow to compile, so only
# cli/main.cpp includes it.
find_package(CLI11 REQUIRED)
add_executable(ezlift
  cli/main.cpp
  cli/mesh_command.cpp
  cli/generate_command.cpp
  cli/zone_model_options.cpp
  cli/decimal_list.cpp
  cli/plan_command.cpp
  cli/compare_command.cpp
  cli/montecarlo_command.cpp
  cli/figures_command.cpp
  cli/view_command.cpp
  cli/risk_command.cpp
  cli/output_checks.cpp
)
target_link_libraries(ezlift PRIVATE ezlift::study ezlift::compare ezlift::planner ezlift::meshes ezlift::geometry CLI11::CLI11)
# The figure tools (Python + matplotlib) are found at run time: $EZLIFT_FIGURES_DIR, else
# BIN/../share/ezlift/figures (installed), else this source tree.
set(EZLIFT_FIGURES_INSTALL_SUBDIR ${CMAKE_INSTALL_DATADIR}/ezlift/figures)
target_compile_definitions(ezlift PRIVATE EZLIFT_VERSION="${PROJECT_VERSION}"
  EZLIFT_FIGURES_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/figures"
  EZLIFT_FIGURES_INSTALL_SUBDIR="${EZLIFT_FIGURES_INSTALL_SUBDIR}")
# The viewer's page code (tools/viewer) and three.js (third_party/three, unpacked by
# tools/setup.sh) likewise: $EZLIFT_VIEWER_DIR / $EZLIFT_THREE_DIR, else
# BIN/../share/ezlift/viewer[/three], else this source tree.
set(EZLIFT_VIEWER_INSTALL_SUBDIR ${CMAKE_INSTALL_DATADIR}/ezlift/viewer)
target_compile_definitions(ezlift PRIVATE
  EZLIFT_VIEWER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/viewer"
  EZLIFT_THREE_SOURCE_DIR="${PROJECT_SOURCE_DIR}/third_party/three"
  EZLIFT_VIEWER_INSTALL_SUBDIR="${EZLIFT_VIEWER_INSTALL_SUBDIR}")
find_package(nlohmann_json REQUIRED)
target_link_libraries(ezlift PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(ezlift PRIVATE ${EZLIFT_WARNINGS})
ezlift_unity_build(ezlift)
# Precompiled headers (build speed only; see the top-level CMakeLists.txt). Not CLI11: only
# cli/main.cpp includes it.
target_precompile_headers(ezlift PRIVATE
  <algorithm> <cmath> <cstdint> <filesystem> <iostream> <memory> <sstream> <string> <vector>
  <Eigen/Core> <nlohmann/json.hpp>
  <ompl/base/SpaceInformation.h> <ompl/geometric/PathGeometric.h>)
install(TARGETS ezlift)
install(DIRECTORY figures/ DESTINATION ${EZLIFT_FIGURES_INSTALL_SUBDIR}
  FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
install(FILES viewer/viewer.html viewer/ezlift_viewer.js DESTINATION ${EZLIFT_VIEWER_INSTALL_SUBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/third_party/three/ DESTINATION ${EZLIFT_VIEWER_INSTALL_SUBDIR}/three OPTIONAL)
