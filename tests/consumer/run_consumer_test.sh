#!/usr/bin/env bash
# The installed package, as an outside user sees it:
#  1. installs ezlift from BUILD_DIR into a temporary prefix and checks the layout (headers under
#     include/ezlift/<module>/, the three libraries, config + version + dependency files);
#  2. checks that no installed text file names the source tree, the build tree or the prefix
#     itself, then moves the prefix elsewhere (relocatable package) before using it;
#  3. builds the examples (SOURCE_DIR/examples) as an outside project with find_package(ezlift)
#     and runs their tests (the same ones ctest runs against the build tree);
#  4. builds tests/consumer (planPath + one TU including every installed header) and runs it;
#  5. checks the version rules (0.1 found; 0.2 and 1.0 not) and that a missing dependency makes
#     find_package(ezlift) fail by name instead of half-working;
#  6. with PYTHON and PY_DIR (the Python package was built): the package is installed under
#     PREFIX/PY_DIR/ezlift (where PYTHON looks for the prefixes /usr and /usr/local), and the
#     moved prefix's package imports, plans and verifies with that interpreter.
# usage: run_consumer_test.sh BUILD_DIR SOURCE_DIR [PYTHON PY_DIR]
set -euo pipefail
BUILD_DIR="$(cd "$1" && pwd)"
SOURCE_DIR="$(cd "$2" && pwd)"
PYTHON="${3:-}"
PY_DIR="${4:-}"
# A fixed scratch directory inside the build tree (not mktemp): with the shared ccache's base
# directory the outside builds then hit the cache on every later run.
TMP="$BUILD_DIR/consumer_test"
rm -rf "$TMP"
mkdir -p "$TMP"
trap 'rm -rf "$TMP"' EXIT
fail() { echo "consumer test: $*" >&2; exit 1; }

cmake --install "$BUILD_DIR" --prefix "$TMP/prefix" >/dev/null
P="$TMP/prefix"
for m in geometry meshes planner compare study; do
  ls "$P"/include/ezlift/$m/*.h >/dev/null 2>&1 || fail "no headers under include/ezlift/$m"
  [ -f "$P/lib/libezlift_$m.a" ] || ls "$P"/lib*/libezlift_$m.* >/dev/null 2>&1 || fail "libezlift_$m not installed"
done
CMAKE_DIR=$(dirname "$(find "$P" -name ezliftConfig.cmake | head -1)")
for f in ezliftConfig.cmake ezliftConfigVersion.cmake ezliftTargets.cmake ezliftDependencies.cmake; do
  [ -f "$CMAKE_DIR/$f" ] || fail "$f not installed"
done
if stray=$(find "$P/include" -type f ! -name '*.h' | grep .); then fail "non-header files installed: $stray"; fi
# Every installed header is public API: none may call itself internal.
if internal=$(grep -rlE "not part of the stable API|namespace ezlift::[a-z]+::detail" "$P/include" | grep .); then
  fail "installed headers that say they are internal: $internal"
fi
if [ -n "$PYTHON" ]; then
  for f in __init__.py __init__.pyi _ezlift.pyi montecarlo.py montecarlo.pyi py.typed; do
    [ -f "$P/$PY_DIR/ezlift/$f" ] || fail "Python package: $PY_DIR/ezlift/$f not installed"
  done
  ls "$P/$PY_DIR"/ezlift/_ezlift*.so >/dev/null 2>&1 || fail "Python package: $PY_DIR/ezlift/_ezlift*.so not installed"
  # With the interpreter's own data prefix as CMAKE_INSTALL_PREFIX (Debian's /usr/bin/python3:
  # /usr/local, the default prefix), PY_DIR is on its sys.path: no PYTHONPATH needed.
  "$PYTHON" - "$PY_DIR" <<'PY' || fail "Python package: PREFIX/$PY_DIR is not on $PYTHON's sys.path for its own prefix"
import os, sys, sysconfig
want = os.path.normpath(os.path.join(sysconfig.get_paths()["data"], sys.argv[1]))
sys.exit(0 if want in [os.path.normpath(p) for p in sys.path] else 1)
PY
fi

# No build-machine paths: grep every installed text file (-I skips the binaries).
for dir in "$SOURCE_DIR" "$BUILD_DIR" "$P"; do
  if hits=$(grep -rIlF "$dir" "$P"); then
    fail "installed files name $dir:"$'\n'"$hits"
  fi
done
mv "$P" "$TMP/moved"
P="$TMP/moved"

# The examples as an outside project, with their own tests.
cmake -S "$SOURCE_DIR/examples" -B "$TMP/examples" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$P" >/dev/null
cmake --build "$TMP/examples" -j 2 >/dev/null
ctest --test-dir "$TMP/examples" --output-on-failure -j 2 | tail -n 4

# planPath and every installed header from outside.
( cd "$P/include" && find ezlift -name '*.h' | sort | sed 's/.*/#include <&>/' ) > "$TMP/all_headers.cpp"
echo 'int main() { return 0; }' >> "$TMP/all_headers.cpp"
cmake -S "$SOURCE_DIR/tests/consumer" -B "$TMP/consumer" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$P" \
  -DALL_HEADERS_CPP="$TMP/all_headers.cpp" >/dev/null
cmake --build "$TMP/consumer" -j 2 >/dev/null
"$TMP/consumer/consumer"
"$TMP/consumer/all_headers"
echo "all $(grep -c include "$TMP/all_headers.cpp") installed headers compile in one outside translation unit"

# Version rules (SameMinorVersion) and a missing dependency.
mkdir -p "$TMP/probe"
cat > "$TMP/probe/CMakeLists.txt" <<'PROBE'
cmake_minimum_required(VERSION 3.16)
project(probe CXX)
find_package(ezlift ${WANT} QUIET)
message(STATUS "ezlift_FOUND=${ezlift_FOUND}")
if(ezlift_FOUND AND NOT TARGET ezlift::planner)
  message(FATAL_ERROR "found without targets")
endif()
PROBE
probe() { rm -rf "$TMP/probe/b"; cmake -S "$TMP/probe" -B "$TMP/probe/b" -DCMAKE_PREFIX_PATH="$P" "$@" 2>&1 | grep -o 'ezlift_FOUND=[A-Za-z01]*' || true; }
[ "$(probe -DWANT=0.1)" = "ezlift_FOUND=1" ] || fail "find_package(ezlift 0.1) failed"
[ "$(probe -DWANT=0.2)" != "ezlift_FOUND=1" ] || fail "find_package(ezlift 0.2) accepted version 0.1.x"
[ "$(probe -DWANT=1.0)" != "ezlift_FOUND=1" ] || fail "find_package(ezlift 1.0) accepted version 0.1.x"
[ "$(probe -DWANT=0.1 -DCMAKE_DISABLE_FIND_PACKAGE_assimp=ON)" != "ezlift_FOUND=1" ] \
  || fail "find_package(ezlift) succeeded without assimp"
# The installed Python package, from the moved prefix, away from the source and build trees.
if [ -n "$PYTHON" ]; then
  (cd "$TMP" && env -u PYTHONHOME PYTHONPATH="$P/$PY_DIR" "$PYTHON" -B - "$P" <<'PY') || fail "Python package: import from the installed prefix failed"
import os, sys
import numpy as np
import ezlift
prefix = os.path.realpath(sys.argv[1])
assert os.path.realpath(ezlift.__file__).startswith(prefix + os.sep), ezlift.__file__
s = ezlift.default_scenario()
r = ezlift.plan(s, iterations=500, seed=1)
assert r.solved and ezlift.verify(s, r).valid
assert ezlift.AnalyticChecker(s).in_collision(np.array([[0.0, 0.0, 0.0]])).tolist() == [False]
print("consumer test: installed Python package: import, plan (%.4f LU), verify: passed" % r.length)
PY
fi
echo "consumer test: install layout, no build paths, relocatable, examples, all headers, versions${PYTHON:+, Python package}: passed"
