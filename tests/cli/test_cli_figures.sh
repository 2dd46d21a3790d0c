#!/usr/bin/env bash
# End-to-end tests of `ezlift figures`, `ezlift sample` and `ezlift plan --figure`: files
# written, exit codes, one-line errors, nothing half-written, a missing matplotlib.
# Usage: test_cli_figures.sh EZLIFT_BINARY TEST_DATA_DIR
set -uo pipefail
EZ="$1"
DATA="$2"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
S="$DATA/figures/scenario_6zones.json"
P="$DATA/figures/path_6zones.json"
pass=0
fail=0

check() {  # check NAME EXPECTED_CODE COMMAND...
  local name="$1" want="$2"
  shift 2
  "$@" >"$TMP/out" 2>"$TMP/err"
  local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "FAIL $name: exit $got, expected $want"; sed 's/^/  | /' "$TMP/err" | head -5
    fail=$((fail + 1)); return 1
  fi
  if [ "$want" -ne 0 ] && [ "$(wc -l <"$TMP/err")" -ne 1 ]; then
    echo "FAIL $name: error message is not one line"; sed 's/^/  | /' "$TMP/err" | head -5
    fail=$((fail + 1)); return 1
  fi
  if grep -q Traceback "$TMP/err"; then echo "FAIL $name: traceback"; fail=$((fail + 1)); return 1; fi
  pass=$((pass + 1))
}
expect_in_err() {
  if grep -qF -- "$2" "$TMP/err"; then pass=$((pass + 1)); else
    echo "FAIL $1: stderr lacks '$2'"; sed 's/^/  | /' "$TMP/err" | head -5; fail=$((fail + 1)); fi
}
expect_files() {  # expect_files NAME DIR FILE...
  local name="$1" dir="$2"; shift 2
  local f
  for f in "$@"; do
    if [ ! -s "$dir/$f" ]; then echo "FAIL $name: $dir/$f missing"; fail=$((fail + 1)); return 1; fi
  done
  pass=$((pass + 1))
}
expect_absent() {  # expect_absent NAME PATH
  if [ -e "$2" ]; then echo "FAIL $1: $2 exists"; fail=$((fail + 1)); else pass=$((pass + 1)); fi
}

for sub in figures sample; do
  check "$sub-help" 0 "$EZ" "$sub" --help
  check "$sub-version" 0 "$EZ" "$sub" --version
done

# figures 1-5 from a scenario and a path (the zones meshed by ezlift for the lifted view)
check figures 0 "$EZ" figures --scenario "$S" --path "$P" --out "$TMP/figs"
expect_files figures "$TMP/figs" plan_view.png plan_view.svg lifted_view.png lifted_view.svg \
  heading_slices.png heading_slices.svg snapshots.png snapshots.svg turn_rate.png turn_rate.svg snapshots.json
[ "$(ls -A "$TMP/figs" | wc -l)" -eq 11 ] && pass=$((pass + 1)) || { echo "FAIL figures: extra files"; ls -A "$TMP/figs"; fail=$((fail + 1)); }
grep -c 'id="ez_[0-9]*"' "$TMP/figs/lifted_view.svg" | grep -qx 6 && pass=$((pass + 1)) || { echo "FAIL lifted view: not 6 zone meshes"; fail=$((fail + 1)); }

# snapshot positions: snapshots.json (Python integration) against ezlift sample (C++ library)
check sample 0 "$EZ" sample --scenario "$S" --path "$P" --count 8 --output "$TMP/sample.csv"
if python3 - "$TMP/figs/snapshots.json" "$TMP/sample.csv" <<'PY'
import csv, json, sys
snaps = json.load(open(sys.argv[1]))["snapshots"]
rows = list(csv.DictReader(open(sys.argv[2])))
assert len(snaps) == len(rows) == 8, (len(snaps), len(rows))
for s, r in zip(snaps, rows):
    assert abs(s["t"] - float(r["t"])) < 1e-12
    for a, k in zip(s["state"], ("x", "y", "psi")):
        assert abs(a - float(r[k])) < 1e-12, (s, r)
PY
then pass=$((pass + 1)); else echo "FAIL snapshots differ from ezlift sample"; fail=$((fail + 1)); fi
check sample-times 0 "$EZ" sample --scenario "$S" --path "$P" --times 0,0.5
[ "$(wc -l <"$TMP/out")" -eq 3 ] && pass=$((pass + 1)) || { echo "FAIL sample --times rows"; fail=$((fail + 1)); }
check sample-late 2 "$EZ" sample --scenario "$S" --path "$P" --times 99
check sample-none 2 "$EZ" sample --scenario "$S" --path "$P"

# Monte Carlo plots from a trials.jsonl
check figures-montecarlo 0 "$EZ" figures --montecarlo "$DATA/figures/montecarlo" --out "$TMP/mc"
expect_files figures-montecarlo "$TMP/mc" montecarlo.png montecarlo.svg

# bad inputs: exit 2, one line, nothing written
check figures-nothing 2 "$EZ" figures --out "$TMP/bad"
check figures-missing-path 2 "$EZ" figures --scenario "$S" --path "$TMP/nope.json" --out "$TMP/bad"
expect_in_err figures-missing-path "nope.json"
echo '{"status": "solved"' >"$TMP/trunc.json"
check figures-invalid-path 2 "$EZ" figures --scenario "$S" --path "$TMP/trunc.json" --out "$TMP/bad"
check figures-bad-scenario 2 "$EZ" figures --scenario "$DATA/bad/r_max_zero.json" --path "$P" --out "$TMP/bad"
expect_in_err figures-bad-scenario "r_max_zero.json"
check figures-missing-scenario 2 "$EZ" figures --scenario "$TMP/none.json" --path "$P" --out "$TMP/bad"
check figures-bad-mesh-ext 2 "$EZ" figures --scenario "$S" --path "$P" --mesh "$TMP/zones.stl" --out "$TMP/bad"
check figures-missing-mesh 2 "$EZ" figures --scenario "$S" --path "$P" --mesh "$TMP/nomesh.obj" --out "$TMP/bad"
check figures-missing-trials 2 "$EZ" figures --montecarlo "$TMP" --out "$TMP/bad"
expect_absent figures-bad "$TMP/bad"
echo x >"$TMP/afile"
check figures-unwritable 2 "$EZ" figures --scenario "$S" --path "$P" --out "$TMP/afile/sub"
check figures-out-is-file 2 "$EZ" figures --scenario "$S" --path "$P" --out "$TMP/afile"

# plan --figure: the plan view as PNG + SVG; bad figure names fail before planning
check plan-figure-no-dir 2 "$EZ" plan --scenario "$S" --iterations 1500 --seed 2 --figure "$TMP/plan/p.png" -q
expect_in_err plan-figure-no-dir "directory does not exist"
mkdir -p "$TMP/plan"
check plan-figure 0 "$EZ" plan --scenario "$S" --iterations 1500 --seed 2 --figure "$TMP/plan/p.png" -q
expect_files plan-figure "$TMP/plan" p.png p.svg
check plan-figure-ext 2 "$EZ" plan --scenario "$S" --iterations 1500 --figure "$TMP/plan/p.jpg"
expect_absent plan-figure-ext "$TMP/plan/p.jpg"

# matplotlib missing: one line naming python3-matplotlib, exit 6, nothing written
mkdir -p "$TMP/fake/matplotlib"
echo "raise ImportError('No module named matplotlib')" >"$TMP/fake/matplotlib/__init__.py"
check figures-no-matplotlib 6 env PYTHONPATH="$TMP/fake" "$EZ" figures --scenario "$S" --path "$P" --out "$TMP/nompl"
expect_in_err figures-no-matplotlib "python3-matplotlib"
expect_absent figures-no-matplotlib "$TMP/nompl"
check plan-no-python 6 env EZLIFT_PYTHON="$TMP/no-such-python" "$EZ" plan --scenario "$S" --iterations 200 --figure "$TMP/plan/q.png" -q
expect_in_err plan-no-python "python3-matplotlib"
expect_absent plan-no-python "$TMP/plan/q.png"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
