#!/usr/bin/env bash
# Output files, pipes, signals and cross-checked path files (ctest "cli_hardening"):
# - figures reads its inputs once (pipes work), bounds the path sampling (exit 2);
# - SIGTERM stops figures' Python child and removes every temporary file and folder; SIGTERM
#   during mesh export leaves no temporary folder; kill -9 of compare --plan kills its child;
# - mesh outputs follow the text outputs' rule (a FIFO is written in place, nothing in /dev);
# - every output is checked before the work, naming its option, and outputs are distinct;
# - verify cross-checks every stated field, caps its problem list; sample walks long paths.
# Usage: test_cli_hardening.sh EZLIFT_BINARY TEST_DATA_DIR [TIME_SCALE]
set -uo pipefail
EZ="$1"
DATA="$2"
SCALE="${3:-1}"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
S="$DATA/figures/scenario_6zones.json"
P="$DATA/figures/path_6zones.json"
FIGTOOL="$DATA/../../tools/figures/ezlift_figures.py"
PY="${EZLIFT_PYTHON:-/usr/bin/python3}"
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL $*"; fail=$((fail + 1)); }

check() {  # check NAME EXPECTED_CODE COMMAND... (a generous limit: no hang)
  local name="$1" want="$2"
  shift 2
  timeout -k 5 $((60 * SCALE)) "$@" >"$TMP/out" 2>"$TMP/err" </dev/null
  local got=$?
  if [ "$got" -ne "$want" ]; then
    bad "$name: exit $got, expected $want"; sed 's/^/  | /' "$TMP/err" | head -5; return 1
  fi
  if [ "$want" -eq 2 ] && { [ "$(wc -l <"$TMP/err")" -ne 1 ] || ! grep -q '^ezlift: ' "$TMP/err"; }; then
    bad "$name: error is not one 'ezlift: ...' line"; sed 's/^/  | /' "$TMP/err" | head -5; return 1
  fi
  ok
}
expect_in_err() {
  if grep -qF -- "$2" "$TMP/err"; then ok; else bad "$1: stderr lacks '$2'"; sed 's/^/  | /' "$TMP/err" | head -5; fi
}
expect_absent() { if [ -e "$2" ]; then bad "$1: $2 exists"; else ok; fi; }
expect_empty_dir() {  # expect_empty_dir NAME DIR: nothing left (temporaries included)
  if [ -n "$(ls -A "$2" 2>/dev/null)" ]; then bad "$1: $2 not empty:"; ls -la "$2" | sed 's/^/  | /'; else ok; fi
}
# wait_for SECONDS COMMAND...: polls COMMAND every 20 ms until it succeeds.
wait_for() {
  local n=$(( $1 * 50 * SCALE )); shift
  while [ "$n" -gt 0 ]; do "$@" && return 0; sleep 0.02; n=$((n - 1)); done
  return 1
}
edit_json() {  # edit_json IN OUT PYTHON-STATEMENTS (on the dict j)
  "$PY" -c "import json,sys; j=json.load(open(sys.argv[1])); $3; json.dump(j, open(sys.argv[2],'w'))" "$1" "$2"
}
have_matplotlib=1
"$PY" -c 'import matplotlib, numpy' 2>/dev/null || have_matplotlib=0

# ---- 5: figures reads each input once: pipes work (scenario, path, mesh) ----
"$EZ" mesh --scenario "$S" --output "$TMP/zones.obj" --max-error 1e-2 -q
if [ "$have_matplotlib" -eq 1 ]; then
  check figures-pipes 0 "$EZ" figures --scenario <(cat "$S") --path <(cat "$P") --mesh <(cat "$TMP/zones.obj") --out "$TMP/pipefigs" -q
  [ "$(ls -A "$TMP/pipefigs" 2>/dev/null | wc -l)" -eq 11 ] && ok || bad "figures-pipes: not 11 files"
else
  echo "SKIP figures-pipes: matplotlib missing"
fi

# mesh --obstacle from a pipe (read once into a private copy; assimp reads by name)
printf 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nf 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n' >"$TMP/cube.obj"
mkdir -p "$TMP/obst_tmp"
TMPDIR="$TMP/obst_tmp" check mesh-obstacle-pipe 0 "$EZ" mesh --scenario "$S" --output "$TMP/with_cube.obj" --max-error 1e-2 --obstacle <(cat "$TMP/cube.obj") -q
grep -q '^g obstacle_0' "$TMP/with_cube.obj" && ok || bad "mesh-obstacle-pipe: no obstacle_0 in the output"
expect_empty_dir mesh-obstacle-pipe-tmp "$TMP/obst_tmp"

# the meshes of another scenario (the default's 16 zones) contradict the 6-zone scenario
"$EZ" mesh --output "$TMP/default_zones.obj" --max-error 1e-2 -q
check figures-foreign-mesh 2 "$EZ" figures --scenario "$S" --path "$P" --mesh "$TMP/default_zones.obj" --out "$TMP/foreign"
expect_in_err figures-foreign-mesh "--mesh"
expect_absent figures-foreign-mesh "$TMP/foreign"

# a path of another scenario: another start, another goal
edit_json "$P" "$TMP/other_start.json" 'j["start"]=[0.5,0.0,0.0]; j.pop("waypoints")'
check figures-foreign-path 2 "$EZ" figures --scenario "$S" --path "$TMP/other_start.json" --out "$TMP/foreign"
expect_in_err figures-foreign-path ": start: "
edit_json "$P" "$TMP/other_goal.json" 'j["goal"]=[0.5,1.0,0.0]'
check figures-foreign-goal 2 "$EZ" figures --scenario "$S" --path "$TMP/other_goal.json" --out "$TMP/foreign"
expect_in_err figures-foreign-goal ": goal: "
expect_absent figures-foreign-path "$TMP/foreign"

# ---- 6: path sampling is bounded (a segment 1e15 LU long) ----
edit_json "$P" "$TMP/huge.json" 'j["segments"]=[{"turn":"L","length":1e15}]; j.pop("waypoints"); j.pop("length")'
mkdir -p "$TMP/hugefigs"
check figures-huge-segment 2 "$EZ" figures --scenario "$S" --path "$TMP/huge.json" --out "$TMP/hugefigs"
expect_in_err figures-huge-segment "segments"
expect_in_err figures-huge-segment "more than 1000000"
expect_empty_dir figures-huge-segment "$TMP/hugefigs"
if [ "$have_matplotlib" -eq 1 ]; then
  check figures-script-huge-segment 2 "$PY" -B "$FIGTOOL" all --scenario "$S" --path "$TMP/huge.json" --out "$TMP/hugefigs"
  expect_in_err figures-script-huge-segment "more than 1000000"
fi
check figures-tiny-mesh-error 2 "$EZ" figures --scenario "$S" --path "$P" --mesh-max-error 1e-7 --out "$TMP/hugefigs"
expect_in_err figures-tiny-mesh-error ": --mesh-max-error: "
check sample-huge-count 2 "$EZ" sample --path "$P" --scenario "$S" --count 1000001

# ---- 7: signals stop children and remove temporary files and folders ----
if [ "$have_matplotlib" -eq 1 ]; then
  mkdir -p "$TMP/tmpdir" "$TMP/sigfigs"
  TMPDIR="$TMP/tmpdir" "$EZ" figures --scenario "$S" --path "$P" --out "$TMP/sigfigs" -q 2>"$TMP/err" &
  ez=$!
  if wait_for 30 pgrep -P "$ez" >/dev/null; then
    child=$(pgrep -P "$ez")
    sleep 0.5
    kill -TERM "$ez"
    wait "$ez"; code=$?
    [ "$code" -eq 143 ] && ok || bad "figures-sigterm: exit $code, expected 143 (SIGTERM)"
    if wait_for 2 bash -c "! kill -0 $child 2>/dev/null"; then ok; else bad "figures-sigterm: Python child $child still running"; kill -9 "$child"; fi
    expect_empty_dir figures-sigterm-tmp "$TMP/tmpdir"
    sleep 1
    expect_empty_dir figures-sigterm-out "$TMP/sigfigs"
  else
    bad "figures-sigterm: no Python child appeared"; kill -9 "$ez"; wait "$ez"
  fi
fi

# SIGTERM while mesh exports: no temporary folder beside the target
mkdir -p "$TMP/meshsig"
"$EZ" mesh --scenario "$S" --output "$TMP/meshsig/k.obj" --max-error 1e-4 -q &
ez=$!
if wait_for 60 bash -c "ls -A '$TMP/meshsig' | grep -q ."; then
  kill -TERM "$ez"
  wait "$ez"; code=$?
  if [ "$code" -eq 143 ]; then
    expect_empty_dir mesh-sigterm "$TMP/meshsig"
  elif [ "$code" -eq 0 ]; then
    echo "SKIP mesh-sigterm: the export finished before the signal"; rm -f "$TMP/meshsig/k.obj"
  else
    bad "mesh-sigterm: exit $code"
  fi
else
  bad "mesh-sigterm: no temporary folder appeared"; kill -9 "$ez"; wait "$ez"
fi

# kill -9 of compare --plan: its planning child dies too (PR_SET_PDEATHSIG)
"$EZ" compare --states 10 --motions 10 --plan --time 60 --runs 1 -q >/dev/null 2>&1 &
ez=$!
if wait_for 30 pgrep -P "$ez" >/dev/null; then
  child=$(pgrep -P "$ez")
  kill -9 "$ez"; wait "$ez" 2>/dev/null
  if wait_for 5 bash -c "! kill -0 $child 2>/dev/null"; then ok; else bad "compare-kill9: planning child $child still running"; kill -9 "$child"; fi
else
  bad "compare-kill9: no planning child appeared"; kill -9 "$ez"; wait "$ez"
fi
# SIGTERM of compare --plan: the same, through the handler
"$EZ" compare --states 10 --motions 10 --plan --time 60 --runs 1 -q >/dev/null 2>&1 &
ez=$!
if wait_for 30 pgrep -P "$ez" >/dev/null; then
  child=$(pgrep -P "$ez")
  kill -TERM "$ez"; wait "$ez"; code=$?
  [ "$code" -eq 143 ] && ok || bad "compare-sigterm: exit $code"
  if wait_for 5 bash -c "! kill -0 $child 2>/dev/null"; then ok; else bad "compare-sigterm: child $child still running"; kill -9 "$child"; fi
else
  bad "compare-sigterm: no planning child appeared"; kill -9 "$ez"; wait "$ez"
fi

# ---- 8: mesh outputs follow the output rule of text outputs ----
mkfifo "$TMP/pipe.obj"
cat "$TMP/pipe.obj" >"$TMP/from_pipe.obj" &
reader=$!
check mesh-fifo 0 "$EZ" mesh --scenario "$S" --output "$TMP/pipe.obj" --max-error 1e-2 -q
wait "$reader"
[ -p "$TMP/pipe.obj" ] && ok || bad "mesh-fifo: the FIFO was replaced"
grep -q '^v ' "$TMP/from_pipe.obj" && ok || bad "mesh-fifo: the reader got no mesh"
mkfifo "$TMP/pipe.gltf"
check mesh-fifo-gltf 2 "$EZ" mesh --scenario "$S" --output "$TMP/pipe.gltf" --max-error 1e-2
expect_in_err mesh-fifo-gltf ".glb"
check mesh-dev 2 "$EZ" mesh --scenario "$S" --output /dev/ezlift_test_full.obj --max-error 1e-2
expect_absent mesh-dev /dev/ezlift_test_full.obj
check plan-mesh-dev 2 "$EZ" plan --iterations 10 --mesh-output /dev/ezlift_test_full.obj
expect_in_err plan-mesh-dev "--mesh-output"
expect_absent plan-mesh-dev /dev/ezlift_test_full.obj

# ---- 12: outputs checked before the work, naming their option; distinct outputs ----
mkdir -p "$TMP/o"
check plan-mesh-output-nodir 2 "$EZ" plan --time 100 --output "$TMP/o/p.json" --mesh-output "$TMP/nodir/m.obj"
expect_in_err plan-mesh-output-nodir ": --mesh-output: "
expect_absent plan-mesh-output-nodir "$TMP/o/p.json"
check plan-output-nodir 2 "$EZ" plan --time 100 --output "$TMP/nodir/p.json"
expect_in_err plan-output-nodir ": --output: "
check plan-output-is-dir 2 "$EZ" plan --time 100 --output "$TMP/o"
check plan-same-outputs 2 "$EZ" plan --time 100 --output "$TMP/o/same.obj" --mesh-output "$TMP/o/same.obj"
expect_in_err plan-same-outputs "the same file as --output"
check plan-same-figure 2 "$EZ" plan --time 100 --output "$TMP/o/f.png" --figure "$TMP/o/f.svg"
expect_in_err plan-same-figure "--figure"
check plan-figure-nodir 2 "$EZ" plan --time 100 --figure "$TMP/nodir/f.png"
expect_in_err plan-figure-nodir ": --figure: "
check plan-mesh-ext 2 "$EZ" plan --time 100 --mesh-output "$TMP/o/m.txt"
expect_in_err plan-mesh-ext ": --mesh-output: "
check generate-output-nodir 2 "$EZ" generate --zones 100000 --output "$TMP/nodir/s.json"
expect_in_err generate-output-nodir ": --output: "
check compare-output-nodir 2 "$EZ" compare --states 100000000 --output "$TMP/nodir/r.json"
check sample-output-nodir 2 "$EZ" sample --scenario "$S" --path "$P" --count 3 --output "$TMP/nodir/s.csv"
touch "$TMP/o/afile"
check figures-out-is-file 2 "$EZ" figures --scenario "$S" --path "$P" --out "$TMP/o/afile"
check figures-out-nodir 2 "$EZ" figures --scenario "$S" --path "$P" --out "$TMP/nodir/x/y"
check mesh-output-nodir 2 "$EZ" mesh --output "$TMP/nodir/m.obj" --max-error 1e-5
[ -z "$(ls -A "$TMP/o" | grep -v '^afile$')" ] && ok || { bad "outputs: files left in $TMP/o"; ls -la "$TMP/o"; }

# ---- 9: verify cross-checks every field the path file states ----
check verify-good 0 "$EZ" verify --scenario "$S" --path "$P"
v() {  # v NAME FIELD PYTHON-EDIT
  edit_json "$P" "$TMP/v.json" "$3"
  check "verify-$1" 5 "$EZ" verify --scenario "$S" --path "$TMP/v.json"
  expect_in_err "verify-$1" ": $2"
}
v length-half length 'j["length"]=0.5'
v length-negative length 'j["length"]=-1'
v length-huge length 'j["length"]=1e308'
v waypoints-two waypoints 'j["waypoints"]=[[0,0,0],[5,5,5]]'
v waypoint-moved "waypoints[3]" 'j["waypoints"][3][0]+=0.01'
v waypoint-heading "waypoints[15]" 'j["waypoints"][15][2]+=0.5'
v goal-position goal 'j["goal"]=[0.5,0.5,0]'
v goal-heading-free goal 'j["goal"][2]=None'
v budget-both time_budget_s 'j["time_budget_s"]=1.0'
v cost-history-time "cost_history[2]" 'j["cost_history"][2][0]=-1.0'
v cost-history-last "cost_history[6]" 'j["cost_history"][-1][1]=1.0'
v first-solution-late first_solution_s 'j["first_solution_s"]=99.0'
v seed-wide seed 'j["seed"]=2**40'
v checker-unknown checker 'j["checker"]="octree"'

# ---- 10: a capped problem list; sample walks a long path in one pass ----
cat >"$TMP/line.json" <<'JSON'
{"domain": {"x": [0, 1], "y": [-0.5, 0.5]}, "vehicle": {"speed": 1.0, "turn_radius": 0.1},
 "start": [0, 0, 0], "goal": [1, 0, 0], "zones": [{"center": [0.5, 0.0], "r_max": 0.3}]}
JSON
"$PY" -c '
import json, sys
n = 1000
json.dump({"status": "solved", "start": [0, 0, 0], "turn_radius": 0.1,
           "segments": [{"turn": "S", "length": 1.0 / n}] * n}, open(sys.argv[1], "w"))' "$TMP/line_path.json"
check verify-capped 5 "$EZ" verify --scenario "$TMP/line.json" --path "$TMP/line_path.json"
lines=$(wc -l <"$TMP/err")
[ "$lines" -le 21 ] && ok || bad "verify-capped: $lines lines of problems"
expect_in_err verify-capped "more problems"
"$PY" -c '
import json, sys
n = 200000
json.dump({"status": "solved", "start": [0, 0, 0], "turn_radius": 0.1,
           "segments": [{"turn": "LSR"[k % 3], "length": 1e-6} for k in range(n)]}, open(sys.argv[1], "w"))' "$TMP/long_path.json"
check sample-long-path 0 "$EZ" sample --path "$TMP/long_path.json" --count 100000 --output "$TMP/long.csv"
[ "$(wc -l <"$TMP/long.csv")" -eq 100001 ] && ok || bad "sample-long-path: wrong row count"

echo "cli_hardening: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
