#!/usr/bin/env bash
# Sets up, builds and runs ezlift's main job on the embedded default scenario; results in out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
mkdir -p out
build/bin/ezlift mesh --output out/default_zones.obj
echo "wrote out/default_zones.obj" >&2
