# The ezlift command line: a thin layer over the libraries. CLI11 is slow to compile, so only
# cli/main.cpp includes it.
find_package(CLI11 REQUIRED)
add_executable(ezlift
  cli/main.cpp
  cli/mesh_command.cpp
  cli/generate_command.cpp
  cli/plan_command.cpp
  cli/compare_command.cpp
  cli/montecarlo_command.cpp
)
target_link_libraries(ezlift PRIVATE ezlift::compare ezlift::planner ezlift::meshes ezlift::geometry CLI11::CLI11)
target_compile_definitions(ezlift PRIVATE EZLIFT_VERSION="${PROJECT_VERSION}")
target_compile_options(ezlift PRIVATE ${EZLIFT_WARNINGS})
install(TARGETS ezlift)
