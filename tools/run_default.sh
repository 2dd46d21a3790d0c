#!/usr/bin/env bash
# Sets up, builds and runs ezlift's main job on the embedded default scenario: plans a path
# (RRT*, analytic checker, 1 s), verifies it, and writes the path, the meshes and the path in the
# lifted space into out/, draws the plan view (out/plan.png, out/plan.svg) and writes the
# interactive page (out/view.html: open it in a browser).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
mkdir -p out
build/bin/ezlift plan --output out/default_path.json --mesh-output out/default_lifted.obj --figure out/plan.png
build/bin/ezlift verify --path out/default_path.json
build/bin/ezlift mesh --output out/default_zones.obj
build/bin/ezlift view --path out/default_path.json --output out/view.html
echo "ezlift: wrote out/default_path.json, out/default_lifted.obj, out/default_zones.obj, out/plan.png, out/plan.svg, out/view.html" >&2
