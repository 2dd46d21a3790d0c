cmake_minimum_required(VERSION 3.16)
project(ezlift VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Collision geometry and planning around dynamic engagement zones")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(EZLIFT_BUILD_TESTS "Build the test suite" ON)
option(EZLIFT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(EZLIFT_BUILD_EXAMPLES "Build the examples (examples/; run by ctest when tests are built)" ON)
option(EZLIFT_PYTHON "Build the Python package `ezlift` (python/; needs Python 3 headers and pybind11)" ON)

# Sanitizer builds (see README, "Sanitizers and fuzzing"; tools/run_tests.sh uses build-asan and
# build-tsan): EZLIFT_SANITIZE=address,undefined or thread instruments ezlift and its tests (not
# the system libraries). EZLIFT_FUZZ=ON (clang only) adds libFuzzer coverage instrumentation and
# builds the fuzz targets of tests/fuzz as libFuzzer programs; without it they are built as plain
# programs that replay their corpus under ctest.
set(EZLIFT_SANITIZE "" CACHE STRING "Sanitizers to build with: empty, address,undefined, or thread")
option(EZLIFT_FUZZ "Build the tests/fuzz targets as libFuzzer programs (clang)" OFF)
if(EZLIFT_SANITIZE)
  if(NOT EZLIFT_SANITIZE MATCHES "^(address|undefined|address,undefined|undefined,address|thread)$")
    message(FATAL_ERROR "EZLIFT_SANITIZE must be address,undefined or thread, got '${EZLIFT_SANITIZE}'")
  endif()
  # Every report is fatal (no recovery), and stacks stay readable.
  add_compile_options(-fsanitize=${EZLIFT_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${EZLIFT_SANITIZE})
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options(-gline-tables-only)
  endif()
endif()
if(EZLIFT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "EZLIFT_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation only where libFuzzer looks: the libraries and the fuzz targets
  # (ezlift_add_module, tests/fuzz). The tests, examples and the CLI keep every sanitizer but
  # not this instrumentation, which only slows their compilation.
  set(EZLIFT_FUZZ_COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()
# ezlift_hot_numeric_sources(FILES...): the few pure-numeric sources where the sanitizer tests
# spend most of their time (the Dubins solver, the analytic checks; docs/ci_time.md has the
# profile). There UBSan's pointer checks (null, alignment, object-size, vptr, pointer-overflow)
# on every Eigen expression stop clang from inlining Eigen's 4-lane kernels, and libFuzzer's
# comparison tracing (trace-cmp, for matching integer magic values in parsers) counts loop
# compares: 0.43 s against 0.13 s for 10^5 shortestDubinsDistance calls. ASan still checks every
# memory access (null dereferences and out-of-bounds included), UBSan every arithmetic check,
# and the coverage counters stay, so the fuzzers still see these sources.
function(ezlift_hot_numeric_sources)
  set(opts "")
  if(EZLIFT_SANITIZE MATCHES "undefined")
    list(APPEND opts -fno-sanitize=alignment,null,object-size,vptr,pointer-overflow)
  endif()
  if(EZLIFT_FUZZ)
    list(APPEND opts -fno-sanitize-coverage=trace-cmp)
  endif()
  if(opts)
    set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS "${opts}")
  endif()
endfunction()

# Build speed (CI builds every tree from scratch on 2 cores; docs/ci_time.md has the figures):
#  - precompiled headers for the heavy headers (OMPL, Eigen, nlohmann/json, gtest) of the
#    libraries, the CLI and the tests (one shared by every test program), with clang (the
#    sanitizer builds) only: there they save 2-3 s of each heavy translation unit, while g++
#    spends as much making its .gch files as it saves. Not with ccache as the compiler launcher:
#    ccache does not cache translation units that use a precompiled header (without extra
#    sloppiness settings), so a ccache build keeps plain includes.
#    -DCMAKE_DISABLE_PRECOMPILE_HEADERS=ON switches them off.
#  - lld (Debian package lld, tools/setup.sh) as the linker when the compiler accepts it.
if(CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache" OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(CMAKE_DISABLE_PRECOMPILE_HEADERS ON)
endif()
#  - unity builds (EZLIFT_UNITY_BUILD, on by default) of the libraries, the CLI and the Python
#    module: each target's sources are compiled in batches of 8 as one translation unit, so the
#    heavy headers (Eigen, OMPL, nlohmann/json, pybind11) are parsed once per batch instead of once
#    per file. Sources with their own compile options (ezlift_hot_numeric_sources) stay alone.
#    Consequence for contributors: file-local names (anonymous namespaces, static functions) must
#    not clash between the files of one target; a shared helper goes into an internal header.
option(EZLIFT_UNITY_BUILD "Compile each library, the CLI and the Python module in unity batches" ON)
# ezlift_unity_build(TARGET [BATCH_SIZE]): BATCH_SIZE files per unity source (default 8; fewer
# for very heavy files, so that both cores stay busy).
function(ezlift_unity_build target)
  set(batch 8)
  if(ARGC GREATER 1)
    set(batch ${ARGV1})
  endif()
  if(EZLIFT_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch})
    # g++ takes a batched .cpp for a header and then warns about its classes with members from
    # its own anonymous namespace (-Wsubobject-linkage): true of a header, not of a source file.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-subobject-linkage)
    endif()
  endif()
endfunction()
option(EZLIFT_USE_LLD "Link with lld (-fuse-ld=lld) when the compiler accepts it" ON)
if(EZLIFT_USE_LLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=lld EZLIFT_HAVE_LLD)
  if(EZLIFT_HAVE_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

include(cmake/ezliftDependencies.cmake)

set(EZLIFT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

# ezlift_add_module(NAME SOURCES... ): the library ezlift_NAME, exported as ezlift::NAME, with
# its public headers under NAME/include and installed under include/ezlift/NAME.
function(ezlift_add_module name)
  add_library(ezlift_${name} ${ARGN})
  add_library(ezlift::${name} ALIAS ezlift_${name})
  set_target_properties(ezlift_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME ezlift_${name})
  target_include_directories(ezlift_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(ezlift_${name} PRIVATE ${EZLIFT_WARNINGS} ${EZLIFT_FUZZ_COMPILE_OPTIONS})
  ezlift_unity_build(ezlift_${name})
  install(TARGETS ezlift_${name} EXPORT ezliftTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
  # The installed headers are the public API: the API reference (docs/Doxyfile) covers them all.
  set_property(GLOBAL APPEND PROPERTY EZLIFT_PUBLIC_INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include)
endfunction()

add_subdirectory(geometry)
add_subdirectory(meshes)
add_subdirectory(planner)
add_subdirectory(compare)
add_subdirectory(study)
add_subdirectory(tools)

# ---- Python: one interpreter for the bindings, their tests and the figure tools ------------
# Debian's interpreter, where python3-matplotlib, python3-numpy and python3-pytest install (a
# python3 earlier on PATH, e.g. pyenv's, may lack them).
if(EXISTS /usr/bin/python3)
  set(EZLIFT_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter of the bindings and the Python tests")
else()
  find_program(EZLIFT_TEST_PYTHON python3 REQUIRED)
endif()
set(EZLIFT_PYTHON_BUILT OFF)
if(EZLIFT_PYTHON AND EZLIFT_SANITIZE)
  # A sanitized extension module needs the sanitizer runtime preloaded into python3.
  message(STATUS "EZLIFT_PYTHON: the Python bindings are not built in sanitizer builds")
elseif(EZLIFT_PYTHON)
  add_subdirectory(python)
endif()

# ---- API reference: `cmake --build build --target docs` (HTML in build/docs/html) ----------
# Over every module's installed headers (collected by ezlift_add_module).
find_program(EZLIFT_DOXYGEN doxygen)
get_property(EZLIFT_PUBLIC_INCLUDE_DIRS GLOBAL PROPERTY EZLIFT_PUBLIC_INCLUDE_DIRS)
list(JOIN EZLIFT_PUBLIC_INCLUDE_DIRS " " EZLIFT_DOXYGEN_INCLUDE_DIRS)
set(EZLIFT_DOXYGEN_COMMAND ${CMAKE_COMMAND} -E env EZLIFT_DOXYGEN_OUTPUT=${PROJECT_BINARY_DIR}/docs
    EZLIFT_VERSION=${PROJECT_VERSION} "EZLIFT_DOXYGEN_INCLUDE_DIRS=${EZLIFT_DOXYGEN_INCLUDE_DIRS}"
    ${EZLIFT_DOXYGEN} docs/Doxyfile)
if(EZLIFT_DOXYGEN)
  add_custom_target(docs COMMAND ${EZLIFT_DOXYGEN_COMMAND} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    COMMENT "API reference (doxygen) in ${PROJECT_BINARY_DIR}/docs/html" VERBATIM)
endif()

if(EZLIFT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EZLIFT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

# ---- install and package config -----------------------------------------------------------
include(CMakePackageConfigHelpers)
install(EXPORT ezliftTargets NAMESPACE ezlift:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ezlift)
configure_package_config_file(cmake/ezliftConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ezliftConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ezlift)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ezliftConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ezliftConfig.cmake ${PROJECT_BINARY_DIR}/ezliftConfigVersion.cmake
  cmake/ezliftDependencies.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ezlift)
