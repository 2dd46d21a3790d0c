find_package(GTest REQUIRED)

# Sanitized code runs several times slower: wall-clock limits (how long a run may take) are
# multiplied by EZLIFT_TEST_TIME_SCALE, the planning budgets of test_plan (how long an anytime
# planner runs, in full) by EZLIFT_TEST_BUDGET_SCALE, and timing assertions (ns per query) are
# left out (EZLIFT_SANITIZED). Planning under ASan+UBSan is about 2-3x slower than the Release
# build (docs/ci_time.md), so 3x budgets reach as far as the Release budgets do.
if(EZLIFT_SANITIZE)
  set(EZLIFT_TEST_TIME_SCALE 6)
  set(EZLIFT_TEST_BUDGET_SCALE 3)
  add_compile_definitions(EZLIFT_SANITIZED=1)
else()
  set(EZLIFT_TEST_TIME_SCALE 1)
  set(EZLIFT_TEST_BUDGET_SCALE 1)
endif()
include(GoogleTest)

# One precompiled header for every test program (build speed only; see the top-level
# CMakeLists.txt): gtest, Eigen, OMPL and the common standard headers, compiled once by this
# never-run program with the test programs' flags and reused by each of them.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/test_pch_main.cpp "int main() { return 0; }\n")
add_executable(ezlift_test_pch EXCLUDE_FROM_ALL ${CMAKE_CURRENT_BINARY_DIR}/test_pch_main.cpp)
set_target_properties(ezlift_test_pch PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(ezlift_test_pch PRIVATE GTest::gtest_main Threads::Threads Eigen3::Eigen ezlift_ompl)
target_compile_options(ezlift_test_pch PRIVATE ${EZLIFT_WARNINGS})
target_precompile_headers(ezlift_test_pch PRIVATE
  <algorithm> <atomic> <chrono> <cmath> <cstdint> <cstdio> <cstring> <filesystem> <fstream>
  <functional> <limits> <map> <memory> <random> <set> <sstream> <stdexcept> <string> <thread>
  <vector>
  <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>
  <ompl/base/SpaceInformation.h> <ompl/base/ProblemDefinition.h> <ompl/geometric/PathGeometric.h>)

# ezlift_add_test(NAME SOURCES... LIBS ...): one GoogleTest executable, its tests registered
# with ctest. Test data lives in tests/data (EZLIFT_TEST_DATA_DIR).
function(ezlift_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main Threads::Threads)
  target_compile_options(${name} PRIVATE ${EZLIFT_WARNINGS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # test_case_count.h
  target_compile_definitions(${name} PRIVATE
    EZLIFT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    EZLIFT_BINARY_DIR="${PROJECT_BINARY_DIR}"
    EZLIFT_TEST_TIME_SCALE=${EZLIFT_TEST_TIME_SCALE}
    EZLIFT_TEST_BUDGET_SCALE=${EZLIFT_TEST_BUDGET_SCALE})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  target_precompile_headers(${name} REUSE_FROM ezlift_test_pch)
  ezlift_unity_build(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# The test programs: one per module (fewer, bigger programs compile faster: with
# EZLIFT_UNITY_BUILD their files are compiled in batches, so gtest, Eigen and OMPL are parsed once
# per batch; docs/ci_time.md). Each file holds the tests of one class or concept, named after it;
# ctest names are the GoogleTest names (Suite.Test), whatever program holds them. File-local
# helpers must not clash between the files of one program (a shared helper goes into a header
# here). Add a test file to its module's list.

# ---- geometry and the I/O layer ----
# White-box: the fast trigonometry and the analytic state check's index (geometry/src).
ezlift_add_test(test_geometry
  geometry/test_angle.cpp
  geometry/test_engagement_zone.cpp
  geometry/test_path_risk.cpp
  geometry/test_analytic_checker.cpp
  geometry/test_dubins.cpp
  geometry/test_fast_trig.cpp
  geometry/test_scenario_io.cpp
  geometry/test_checker_kind.cpp
  geometry/test_scenario_generator.cpp
  geometry/test_termination_cleanup.cpp
  geometry/test_zone_models.cpp
  geometry/test_zone_state_index.cpp
  geometry/test_planar_grid.cpp
  io/test_strict_json.cpp
  io/test_atomic_file.cpp
  LIBS ezlift::geometry)
target_include_directories(test_geometry PRIVATE ${PROJECT_SOURCE_DIR}/geometry/src)

# ---- meshes ----
# White-box: the mesh world's narrowphase and broadphase (meshes/src).
ezlift_add_test(test_meshes
  meshes/test_mesh_io.cpp
  meshes/test_ply_input_guard.cpp
  meshes/test_polyline_tube.cpp
  meshes/test_cardioid_mesher.cpp
  meshes/test_point_in_mesh.cpp
  meshes/test_mesh_world.cpp
  meshes/test_mesh_narrowphase.cpp
  LIBS ezlift::meshes assimp::assimp fcl)
target_include_directories(test_meshes PRIVATE ${PROJECT_SOURCE_DIR}/meshes/src)

# ---- planner ----
# White-box: the free-heading goal, the neighbour grid and the lifted cost-to-go (planner/src).
ezlift_add_test(test_planner
  planner/test_planner_factory.cpp
  planner/test_planner_kind.cpp
  planner/test_free_heading_goal.cpp
  planner/test_path_postprocessing.cpp
  planner/test_hybrid_astar.cpp
  planner/test_lifted_cost_to_go.cpp
  planner/test_risk_level.cpp
  planner/test_problem_setup.cpp
  LIBS ezlift::planner ezlift::meshes)
target_include_directories(test_planner PRIVATE ${PROJECT_SOURCE_DIR}/planner/src)
# planPath end to end; its own program because asan_slow_unwind.cpp gives it ASan's slow
# unwinder (the OMPL leak suppressions need full stacks; tools/sanitizers/lsan.supp).
ezlift_add_test(test_plan
  planner/test_plan.cpp
  planner/test_rrt_connect.cpp
  planner/test_connect_then_rrtstar.cpp
  planner/test_path_io.cpp
  planner/test_path_record_check.cpp
  geometry/test_path_verifier.cpp
  geometry/test_control_path.cpp
  planner/asan_slow_unwind.cpp
  LIBS ezlift::planner ezlift::meshes)
# Plans and queries from several threads on shared worlds; also built and run under
# ThreadSanitizer (tools/run_tests.sh builds only the programs its TSan tests are in).
ezlift_add_test(test_concurrency planner/test_concurrency.cpp LIBS ezlift::planner ezlift::meshes)
target_include_directories(test_concurrency PRIVATE ${PROJECT_SOURCE_DIR}/planner/src)

# ---- compare and study ----
ezlift_add_test(test_study
  compare/test_checker_comparison.cpp
  study/test_monte_carlo.cpp
  study/test_monte_carlo_protocol.cpp
  study/test_monte_carlo_trial.cpp
  study/test_monte_carlo_records.cpp
  study/test_monte_carlo_summary.cpp
  study/test_trials_file.cpp
  study/test_child_process.cpp
  study/test_plan_comparison.cpp
  LIBS ezlift::study ezlift::compare ezlift::planner ezlift::geometry nlohmann_json::nlohmann_json)

# ---- command line ----
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:ezlift> ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(cli PROPERTIES TIMEOUT 600)
add_test(NAME montecarlo_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_montecarlo.sh $<TARGET_FILE:ezlift>)
set_tests_properties(montecarlo_cli PROPERTIES TIMEOUT 600)
# A throw-away single-node Slurm cluster (installs slurm-wlm + munge with apt when missing).
add_test(NAME montecarlo_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm.sh $<TARGET_FILE:ezlift> ${PROJECT_SOURCE_DIR})
set_tests_properties(montecarlo_slurm PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
# ---- figures (Python + matplotlib, tools/figures) ----
# EZLIFT_TEST_PYTHON: Debian's interpreter, chosen at the top level (the bindings use it too).
add_test(NAME figures COMMAND ${EZLIFT_TEST_PYTHON} -B ${CMAKE_CURRENT_SOURCE_DIR}/figures/test_figures.py)
set_tests_properties(figures PROPERTIES TIMEOUT 600 ENVIRONMENT
  "EZLIFT_BINARY=$<TARGET_FILE:ezlift>;EZLIFT_TEST_DATA_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data;EZLIFT_FIGURES_DIR=${PROJECT_SOURCE_DIR}/tools/figures")
add_test(NAME cli_figures COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_figures.sh $<TARGET_FILE:ezlift> ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(cli_figures PROPERTIES TIMEOUT 600)
# ---- the Python package (python/; docs/python.md): pytest, with the interpreter it is built for ----
if(EZLIFT_PYTHON_BUILT)
  foreach(t package scenario checkers dubins plan risk meshes montecarlo)
    add_test(NAME python_${t} COMMAND ${EZLIFT_TEST_PYTHON} -B -m pytest -q -p no:cacheprovider
             ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${t}.py)
    set_tests_properties(python_${t} PROPERTIES TIMEOUT 300 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;EZLIFT_BINARY=$<TARGET_FILE:ezlift>;EZLIFT_TEST_DATA_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data")
  endforeach()
endif()
# ---- the viewer (ezlift view): the CLI in every build, the page in a real browser (release) ----
add_test(NAME cli_view COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_view.sh $<TARGET_FILE:ezlift> ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(cli_view PROPERTIES TIMEOUT 600)
add_test(NAME viewer_browser COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/test_viewer_browser.sh $<TARGET_FILE:ezlift> ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(viewer_browser PROPERTIES TIMEOUT 300)
# Bad input for every subcommand and option (files, outputs, budgets, degenerate geometry).
add_test(NAME cli_zone_models COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_zone_models.sh $<TARGET_FILE:ezlift> ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(cli_zone_models PROPERTIES TIMEOUT 600)
add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_bad_input.sh $<TARGET_FILE:ezlift> ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(cli_bad_input PROPERTIES TIMEOUT 900)
# Every planner, with a time and an iteration budget, on three scenarios: ends in time, within memory.
add_test(NAME cli_planners COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_planners.sh $<TARGET_FILE:ezlift> ${CMAKE_CURRENT_SOURCE_DIR}/data ${EZLIFT_TEST_TIME_SCALE})
set_tests_properties(cli_planners PROPERTIES TIMEOUT 900)
# Output files, pipes, signals, cross-checked path files (outputs checked before the work).
add_test(NAME cli_hardening COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_hardening.sh $<TARGET_FILE:ezlift> ${CMAKE_CURRENT_SOURCE_DIR}/data ${EZLIFT_TEST_TIME_SCALE})
set_tests_properties(cli_hardening PROPERTIES TIMEOUT 600)
# Risk: path-file risk blocks, plan --range-scale/--max-risk, the `ezlift risk` sweep (resume
# after SIGKILL, busy directory, bad input). Under the sanitizers without the figure (matplotlib).
if(EZLIFT_SANITIZE)
  set(EZLIFT_RISK_TEST_FLAGS --no-figure)
else()
  set(EZLIFT_RISK_TEST_FLAGS "")
endif()
add_test(NAME cli_risk COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_risk.sh $<TARGET_FILE:ezlift> ${EZLIFT_RISK_TEST_FLAGS})
set_tests_properties(cli_risk PROPERTIES TIMEOUT 600)
# (CLI tests above this line)
# ctest -j starts the tests with the highest COST first. A fresh build tree has no timings of
# earlier runs (Testing/Temporary/CTestCostData.txt), and these long script tests, declared
# last, would otherwise start last and leave one core idle at the end: their costs are their
# rough Release run times in seconds (the gtest cases take well under 10 s each).
set_tests_properties(cli_bad_input PROPERTIES COST 35)
set_tests_properties(viewer_browser PROPERTIES COST 23)
set_tests_properties(figures cli PROPERTIES COST 22)
set_tests_properties(cli_figures PROPERTIES COST 18)
set_tests_properties(cli_hardening PROPERTIES COST 17)
set_tests_properties(montecarlo_cli montecarlo_slurm PROPERTIES COST 13)
set_tests_properties(cli_planners PROPERTIES COST 12)
set_tests_properties(cli_risk cli_zone_models PROPERTIES COST 15)

# ---- API reference: doxygen over the installed headers, failing on any warning ----
if(EZLIFT_DOXYGEN)
  add_test(NAME doxygen COMMAND ${EZLIFT_DOXYGEN_COMMAND} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
else()
  add_test(NAME doxygen COMMAND bash -c "echo 'doxygen not found: run tools/setup.sh' >&2; exit 1")
endif()
set_tests_properties(doxygen PROPERTIES TIMEOUT 300)

# ---- fuzz targets (their corpora replayed as tests; libFuzzer programs with EZLIFT_FUZZ) ----
add_subdirectory(fuzz)

# ---- installed package ----
# (not in sanitizer builds: the installed libraries would need the sanitizer runtime, and the
# test is about packaging, which the plain build checks)
if(NOT EZLIFT_SANITIZE)
  if(EZLIFT_PYTHON_BUILT)
    set(EZLIFT_CONSUMER_PYTHON ${EZLIFT_TEST_PYTHON} ${EZLIFT_PYTHON_INSTALL_DIR})
  endif()
  add_test(NAME consumer_find_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${EZLIFT_CONSUMER_PYTHON})
  set_tests_properties(consumer_find_package PROPERTIES TIMEOUT 600 COST 26)
endif()

if(EZLIFT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
