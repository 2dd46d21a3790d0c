#!/usr/bin/env bash
# Sets up, builds and runs the whole ezlift test suite, in timed stages:
#   release  build/ (Release, g++): every ctest test.
#   asan     build-asan/ (clang, AddressSanitizer + UndefinedBehaviorSanitizer, libFuzzer
#            coverage): every ctest test that runs ezlift's own compiled code (see ASAN_EXCLUDE).
#   tsan     build-tsan/ (clang, ThreadSanitizer): the concurrency tests.
#   fuzz     each libFuzzer target of build-asan for EZLIFT_FUZZ_SECONDS (default 10) seconds,
#            from its seed corpus in tests/fuzz/corpus; new inputs go to build-asan/fuzz/.
#            EZLIFT_FUZZ_SEED (default 1) fixes libFuzzer's seed, so CI's short run takes the same
#            inputs every time (a slower machine only stops earlier) and never fails on a commit
#            that did not cause it; EZLIFT_FUZZ_SEED=0 lets libFuzzer pick a new seed per run.
# EZLIFT_TEST_STAGES (default "release,asan,tsan,fuzz") picks stages, e.g. EZLIFT_TEST_STAGES=release
# for the plain suite only. Every sanitizer report is fatal; the first failing stage stops the
# run with a non-zero exit code. A summary of the stages' times ends the output.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
STAGES=",${EZLIFT_TEST_STAGES:-release,asan,tsan,fuzz},"
FUZZ_SECONDS=${EZLIFT_FUZZ_SECONDS:-10}
FUZZ_SEED=${EZLIFT_FUZZ_SEED:-1}
JOBS=$(nproc)
# New build trees use Ninja when installed (tools/setup.sh installs it): it keeps every core busy
# across target boundaries. An existing build tree keeps its generator.
bash tools/setup.sh
if [ -z "${CMAKE_GENERATOR:-}" ] && command -v ninja >/dev/null 2>&1; then export CMAKE_GENERATOR=Ninja; fi

# Not run under ASan: the Slurm cluster test (daemons, no ezlift code beyond what montecarlo_cli
# covers), doxygen and the consumer package test (no ezlift code runs; the latter is not built in
# sanitizer builds), the Python figure tests (matplotlib's run time, not ezlift's), and the
# Python package's tests and examples (python_*: an ASan-instrumented extension module would need
# the sanitizer runtime preloaded into python3 with LD_PRELOAD, so sanitizer builds do not build
# the package at all; the C++ code it calls is covered by the C++ tests under ASan).
ASAN_EXCLUDE='^(montecarlo_slurm|doxygen|figures|viewer_browser|python_.*)$'
TSAN_TESTS='^(Concurrency\.|MeshWorld\.Concurrent|PointInMesh\.FastAndThreadSafe)'
TSAN_TARGETS=(test_concurrency test_meshes)

SAN_CMAKE=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang
           -DEZLIFT_BUILD_BENCHMARKS=OFF)
# ASan's fast unwinder (the default): the full unwind on every malloc made allocation-heavy runs
# (JSON parsing, the CLI scripts) up to 6x slower; test_plan asks for it itself (lsan.supp).
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1"
export LSAN_OPTIONS="suppressions=$ROOT/tools/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$ROOT/tools/sanitizers/ubsan.supp"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$ROOT/tools/sanitizers/tsan.supp"

TIMES=()
stage() {  # stage NAME COMMAND...: runs one stage, timed
  local name=$1 start end
  shift
  echo "==== stage $name ===="
  start=$(date +%s)
  "$@"
  end=$(date +%s)
  TIMES+=("$name $((end - start)) s")
  echo "==== stage $name passed in $((end - start)) s ===="
}
wants() { [[ $STAGES == *",$1,"* ]]; }

release() {
  bash tools/build.sh
  ctest --test-dir build --output-on-failure -j "$JOBS" --timeout 900
}

asan() {
  bash tools/setup.sh
  cmake -S . -B build-asan "${SAN_CMAKE[@]}" -DEZLIFT_SANITIZE=address,undefined -DEZLIFT_FUZZ=ON >/dev/null
  cmake --build build-asan -j "$JOBS"
  ctest --test-dir build-asan --output-on-failure -j "$JOBS" --timeout 1800 -E "$ASAN_EXCLUDE"
}

tsan() {
  bash tools/setup.sh
  cmake -S . -B build-tsan "${SAN_CMAKE[@]}" -DEZLIFT_SANITIZE=thread >/dev/null
  cmake --build build-tsan -j "$JOBS" --target "${TSAN_TARGETS[@]}"
  # ctest lists every test of the build tree; only the TSan targets were built.
  ctest --test-dir build-tsan --output-on-failure --timeout 1800 -R "$TSAN_TESTS"
}

fuzz() {
  [ -x build-asan/bin/fuzz_scenario ] || { echo "fuzz: build-asan has no fuzzers (run the asan stage)" >&2; return 1; }
  local t pids=() names=() failed=0 i
  for t in tests/fuzz/corpus/*/; do
    t=$(basename "$t")
    mkdir -p "build-asan/fuzz/$t/corpus" "build-asan/fuzz/$t/artifacts"
    # One process per target, JOBS at a time; a crash, leak, timeout (10 s per input) or
    # out-of-memory (2 GB) stops its target and fails the stage.
    "build-asan/bin/fuzz_$t" -max_total_time="$FUZZ_SECONDS" -seed="$FUZZ_SEED" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="build-asan/fuzz/$t/artifacts/" "build-asan/fuzz/$t/corpus" "tests/fuzz/corpus/$t" \
      >"build-asan/fuzz/$t/log" 2>&1 &
    pids+=($!)
    names+=("$t")
    if [ "${#pids[@]}" -ge "$JOBS" ]; then
      wait "${pids[0]}" || { failed=1; echo "fuzz_${names[0]} FAILED: build-asan/fuzz/${names[0]}/log" >&2; }
      grep -E '^stat::number_of_executed_units|^stat::new_units_added' "build-asan/fuzz/${names[0]}/log" | sed "s/^/fuzz_${names[0]} /" || true
      pids=("${pids[@]:1}")
      names=("${names[@]:1}")
    fi
  done
  for i in "${!pids[@]}"; do
    wait "${pids[$i]}" || { failed=1; echo "fuzz_${names[$i]} FAILED: build-asan/fuzz/${names[$i]}/log" >&2; }
    grep -E '^stat::number_of_executed_units|^stat::new_units_added' "build-asan/fuzz/${names[$i]}/log" | sed "s/^/fuzz_${names[$i]} /" || true
  done
  if [ "$failed" -ne 0 ]; then
    tail -n 40 build-asan/fuzz/*/log >&2
    echo "fuzz: a target failed; its input is in build-asan/fuzz/TARGET/artifacts/ (add it to tests/fuzz/corpus/TARGET/ once fixed)" >&2
    return 1
  fi
}

total_start=$(date +%s)
for s in release asan tsan fuzz; do
  if wants "$s"; then stage "$s" "$s"; fi
done
summary=$(IFS=','; echo "${TIMES[*]}")
echo "==== all stages passed in $(($(date +%s) - total_start)) s: ${summary//,/, } ===="
