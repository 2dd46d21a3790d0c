#!/usr/bin/env bash
# Configures and builds ezlift into build/ (Release). Extra arguments go to cmake's configure.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
# Ninja keeps both cores busy across target boundaries (make waits for a target's libraries
# before compiling its sources). Only a new build tree takes it: an existing one keeps its
# generator.
if [ -z "${CMAKE_GENERATOR:-}" ] && command -v ninja >/dev/null 2>&1; then export CMAKE_GENERATOR=Ninja; fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j "$(nproc)"
