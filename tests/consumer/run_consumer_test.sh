#!/usr/bin/env bash
# Installs ezlift from BUILD_DIR into a temporary prefix, builds the consumer project against
# it with find_package(ezlift), runs it, and checks the installed files name no build paths.
set -euo pipefail
BUILD_DIR="$1"
SRC_DIR="$(cd "$(dirname "$0")" && pwd)"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cmake --install "$BUILD_DIR" --prefix "$TMP/prefix" >/dev/null
if grep -rqF "$(cd "$BUILD_DIR/.." && pwd)" "$TMP/prefix/lib/cmake/ezlift" "$TMP/prefix/include"; then
  echo "installed package files mention the source/build tree:"; grep -rlF "$(cd "$BUILD_DIR/.." && pwd)" "$TMP/prefix/lib/cmake/ezlift" "$TMP/prefix/include"
  exit 1
fi
cmake -S "$SRC_DIR" -B "$TMP/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$TMP/prefix" >/dev/null
cmake --build "$TMP/build" -j 2 >/dev/null
"$TMP/build/consumer"
echo "1 passed, 0 failed"
