#!/usr/bin/env bash
# Sets up, builds and runs the whole ezlift test suite through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 900
