# Fuzz targets (see docs/testing.md). Each fuzz_NAME.cpp defines
# LLVMFuzzerTestOneInput and checks properties with FUZZ_CHECK; tests/fuzz/corpus/NAME/ is its
# seed corpus and holds every input that once crashed it (regressions).
#  - EZLIFT_FUZZ=ON (clang): libFuzzer programs build/bin/fuzz_NAME; a run:
#      build-asan/bin/fuzz_NAME -max_total_time=60 NEW_CORPUS_DIR tests/fuzz/corpus/NAME
#  - always: ctest "fuzz_corpus_NAME" replays the corpus once (libFuzzer's -runs=0, or
#    replay_main.cpp in builds without libFuzzer), so every past crash stays a test.
set(EZLIFT_FUZZ_TARGETS scenario path_file mesh_import dubins planner_params trial_records)
set(fuzz_libs_scenario ezlift::geometry ezlift::planner)
set(fuzz_libs_path_file ezlift::planner ezlift::geometry)
set(fuzz_libs_mesh_import ezlift::meshes)
set(fuzz_libs_dubins ezlift::geometry)
set(fuzz_libs_planner_params ezlift::planner ezlift::geometry)
set(fuzz_libs_trial_records ezlift::study ezlift::planner ezlift::geometry)

foreach(t ${EZLIFT_FUZZ_TARGETS})
  if(EZLIFT_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    set(replay_args -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  else()
    add_executable(fuzz_${t} fuzz_${t}.cpp replay_main.cpp)
    set(replay_args ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  endif()
  target_link_libraries(fuzz_${t} PRIVATE ${fuzz_libs_${t}})
  target_compile_options(fuzz_${t} PRIVATE ${EZLIFT_WARNINGS} ${EZLIFT_FUZZ_COMPILE_OPTIONS})
  set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  add_test(NAME fuzz_corpus_${t} COMMAND fuzz_${t} ${replay_args})
  set_tests_properties(fuzz_corpus_${t} PROPERTIES TIMEOUT 300 LABELS fuzz)
endforeach()
# The record builders the study tests share (tests/study/study_records.h).
target_include_directories(fuzz_trial_records PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
# SORRT*'s sampler leaks inside OMPL (tools/sanitizers/lsan.supp): matching that suppression
# needs full malloc stacks, which this target asks for itself (as test_plan does).
target_sources(fuzz_planner_params PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../planner/asan_slow_unwind.cpp)
