# ezlift's examples. Built two ways, with the same tests:
#  - inside ezlift's build (add_subdirectory from the top level; the ezlift:: targets exist), run
#    by ctest against the build tree;
#  - as an outside project against an installed ezlift (tests/consumer/run_consumer_test.sh):
#      cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/your/prefix
#      cmake --build build-examples && ctest --test-dir build-examples
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.16)
  project(ezlift_examples LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release)
  endif()
  find_package(ezlift 0.1 REQUIRED)
  enable_testing()
  set(EZLIFT_EXAMPLE_DATA ${CMAKE_CURRENT_SOURCE_DIR}/../tests/data)
else()
  set(EZLIFT_EXAMPLE_DATA ${PROJECT_SOURCE_DIR}/tests/data)
endif()

# ezlift_example(NAME SOURCE LIBS...): one example program, output in the build's examples/.
function(ezlift_example name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN})
  if(EZLIFT_WARNINGS)
    target_compile_options(${name} PRIVATE ${EZLIFT_WARNINGS})
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

ezlift_example(example_hand_written_rrt hand_written_rrt.cpp ezlift::geometry)
ezlift_example(example_ompl_simple_setup ompl_simple_setup.cpp ezlift::planner)
ezlift_example(example_mesh_world_queries mesh_world_queries.cpp ezlift::meshes)

# Each example exits 0 only when it did what it says (solved + verified; every check held).
add_test(NAME example_hand_written_rrt COMMAND example_hand_written_rrt)
add_test(NAME example_ompl_simple_setup COMMAND example_ompl_simple_setup 1.0)
add_test(NAME example_mesh_world_queries
         COMMAND example_mesh_world_queries ${EZLIFT_EXAMPLE_DATA}/default_scenario.json
                 ${CMAKE_CURRENT_BINARY_DIR}/example_zones.obj)
set_tests_properties(example_hand_written_rrt example_ompl_simple_setup example_mesh_world_queries
                     PROPERTIES TIMEOUT 300)

# The Python examples (examples/python), inside ezlift's build when the package is built, run
# with the interpreter it is built for.
if(EZLIFT_PYTHON_BUILT)
  set(_py ${EZLIFT_TEST_PYTHON} -B)
  add_test(NAME python_example_plan_and_plot
           COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/python/plan_and_plot.py ${CMAKE_CURRENT_BINARY_DIR}/plan_and_plot.png)
  add_test(NAME python_example_heading_slice
           COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/python/heading_slice.py ${CMAKE_CURRENT_BINARY_DIR}/heading_slice.png)
  add_test(NAME python_example_analytic_vs_mesh
           COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/python/analytic_vs_mesh.py --states 100000)
  set_tests_properties(python_example_plan_and_plot python_example_heading_slice python_example_analytic_vs_mesh
                       PROPERTIES TIMEOUT 300 ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endif()
