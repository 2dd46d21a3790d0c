#!/usr/bin/env bash
# End-to-end tests of the ezlift command line: exit codes, one-line errors, no partial outputs,
# determinism with --iterations, and plan -> verify.
# Usage: test_cli.sh EZLIFT_BINARY TEST_DATA_DIR
set -uo pipefail
EZ="$1"
DATA="$2"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
pass=0
fail=0

check() {  # check NAME EXPECTED_CODE COMMAND...
  local name="$1" want="$2"
  shift 2
  "$@" >"$TMP/out" 2>"$TMP/err"
  local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "FAIL $name: exit $got, expected $want"; sed 's/^/  | /' "$TMP/err" | head -5
    fail=$((fail + 1))
    return 1
  fi
  if [ "$want" -eq 2 ]; then
    local lines
    lines=$(wc -l <"$TMP/err")
    if [ "$lines" -ne 1 ]; then
      echo "FAIL $name: error message is $lines lines, expected one"; sed 's/^/  | /' "$TMP/err" | head -5
      fail=$((fail + 1))
      return 1
    fi
  fi
  pass=$((pass + 1))
  return 0
}

expect_in_err() {  # expect_in_err NAME TEXT
  if grep -qF -- "$2" "$TMP/err"; then pass=$((pass + 1)); else
    echo "FAIL $1: stderr lacks '$2'"; sed 's/^/  | /' "$TMP/err" | head -5; fail=$((fail + 1)); fi
}

# --help / --version everywhere
check help 0 "$EZ" --help
check version 0 "$EZ" --version
for sub in plan verify mesh generate compare; do
  check "$sub-help" 0 "$EZ" "$sub" --help
  check "$sub-version" 0 "$EZ" "$sub" --version
done
check no-subcommand 2 "$EZ"
check unknown-subcommand 2 "$EZ" fly
check unknown-option 2 "$EZ" plan --bogus

# generate
check generate 0 "$EZ" generate --zones 8 --seed 3 --output "$TMP/s8.json"
check generate-stdout 0 "$EZ" generate --zones 4 --seed 3
check generate-negative 2 "$EZ" generate --zones -1
check generate-huge 2 "$EZ" generate --zones 1000000000
check generate-missing-dir 2 "$EZ" generate --zones 4 --output "$TMP/no/such/dir/s.json"

# mesh
check mesh-default 0 "$EZ" mesh --output "$TMP/zones.obj" --max-error 1e-2
[ -s "$TMP/zones.obj" ] && pass=$((pass + 1)) || { echo "FAIL mesh output missing"; fail=$((fail + 1)); }
check mesh-bad-ext 2 "$EZ" mesh --output "$TMP/zones.xyz"
check mesh-bad-error 2 "$EZ" mesh --output "$TMP/z.obj" --max-error -1
check mesh-nan-error 2 "$EZ" mesh --output "$TMP/z.obj" --max-error nan
check mesh-missing-scenario 2 "$EZ" mesh --scenario "$TMP/nope.json" --output "$TMP/z.obj"
expect_in_err mesh-missing-scenario "nope.json"
check mesh-dir-scenario 2 "$EZ" mesh --scenario "$TMP" --output "$TMP/z.obj"
[ ! -e "$TMP/z.obj" ] && pass=$((pass + 1)) || { echo "FAIL partial mesh output left"; fail=$((fail + 1)); }

# bad scenarios: every fixture fails with exit 2 and one line naming the file
for f in "$DATA"/bad/*.json; do
  [ -e "$f" ] || continue
  check "bad-scenario-$(basename "$f")" 2 "$EZ" plan --scenario "$f" --time 0.05 --output "$TMP/bad.json"
  expect_in_err "bad-scenario-$(basename "$f")" "$(basename "$f")"
done
[ ! -e "$TMP/bad.json" ] && pass=$((pass + 1)) || { echo "FAIL path written for a bad scenario"; fail=$((fail + 1)); }

# plan: bad options
check plan-bad-planner 2 "$EZ" plan --planner nosuch --time 0.05
check plan-bad-checker 2 "$EZ" plan --checker magic --time 0.05
check plan-bad-param 2 "$EZ" plan --param range --time 0.05
check plan-unsound-param 2 "$EZ" plan --param delay_collision_checking=0 --time 0.05
check plan-zero-time 2 "$EZ" plan --time 0
check plan-negative-time 2 "$EZ" plan --time -1
check plan-huge-time 2 "$EZ" plan --time 1e9
check plan-zero-iterations 2 "$EZ" plan --iterations 0

# start inside a zone is bad input for plan
cat >"$TMP/start_inside.json" <<'JSON'
{"domain": {"x": [0, 1], "y": [0, 1]}, "vehicle": {"speed": 1.0, "turn_radius": 0.1},
 "start": [0, 0, 0], "goal": [1, 1, 0], "zones": [{"center": [0.05, 0.0], "r_max": 0.15}]}
JSON
check plan-start-inside 2 "$EZ" plan --scenario "$TMP/start_inside.json" --time 0.05
expect_in_err plan-start-inside "start"

# plan -> verify, both checkers; determinism with --iterations
check plan-analytic 0 "$EZ" plan --time 0.5 --output "$TMP/p1.json"
check verify-analytic 0 "$EZ" verify --path "$TMP/p1.json"
check plan-mesh 0 "$EZ" plan --checker mesh --time 0.5 --output "$TMP/p2.json" --mesh-output "$TMP/lifted.glb"
check verify-mesh 0 "$EZ" verify --path "$TMP/p2.json"
# every planner name plans the default scenario into a verified path (rrtconnect: ezlift's own,
# backward goal tree; hybrid-astar: ezlift's hybrid A*; --param with its OMPL name)
for pl in rrtconnect hybrid-astar informed-rrtstar bitstar; do
  check "plan-$pl" 0 "$EZ" plan --planner "$pl" --time 1 --output "$TMP/pl-$pl.json" --quiet
  check "verify-$pl" 0 "$EZ" verify --path "$TMP/pl-$pl.json"
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if d["planner"] == sys.argv[2] and d["status"] == "solved" else 1)' \
    "$TMP/pl-$pl.json" "$pl" && pass=$((pass + 1)) || { echo "FAIL plan-$pl: path file's planner/status"; fail=$((fail + 1)); }
done
check plan-rrtconnect-range 0 "$EZ" plan --planner rrtconnect --param range=0.15 --checker mesh --time 1 --output "$TMP/rc.json" --quiet
check verify-rrtconnect-range 0 "$EZ" verify --path "$TMP/rc.json"
check plan-rrtconnect-bad-range 2 "$EZ" plan --planner rrtconnect --param range=-1 --time 1
check plan-iter-a 0 "$EZ" plan --iterations 3000 --seed 5 --output "$TMP/a.json"
check plan-iter-b 0 "$EZ" plan --iterations 3000 --seed 5 --output "$TMP/b.json"
if cmp -s <(python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(json.dumps(d["segments"]))' "$TMP/a.json") \
          <(python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(json.dumps(d["segments"]))' "$TMP/b.json"); then
  pass=$((pass + 1)); else echo "FAIL --iterations not deterministic"; fail=$((fail + 1)); fi
# connect-rrtstar's restarts are allowed termination checks, not seconds: deterministic too.
CR=(plan --planner connect-rrtstar --iterations 2000 --seed 5 --param restarts=4 --param connect.primitive=0.5 --quiet)
check plan-iter-connect-a 0 "$EZ" "${CR[@]}" --output "$TMP/ca.json"
check plan-iter-connect-b 0 "$EZ" "${CR[@]}" --output "$TMP/cb.json"
if cmp -s <(python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(json.dumps(d["segments"]))' "$TMP/ca.json") \
          <(python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(json.dumps(d["segments"]))' "$TMP/cb.json"); then
  pass=$((pass + 1)); else echo "FAIL connect-rrtstar --iterations not deterministic"; fail=$((fail + 1)); fi

# verify: a tampered path fails with exit 5; a no_solution file and garbage are bad input
python3 - "$TMP/p1.json" "$TMP/tampered.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d["segments"][0]["length"] += 0.05
json.dump(d, open(sys.argv[2], "w"))
PY
check verify-tampered 5 "$EZ" verify --path "$TMP/tampered.json"
echo 'not json' >"$TMP/garbage.json"
check verify-garbage 2 "$EZ" verify --path "$TMP/garbage.json"
: >"$TMP/empty.json"
check verify-empty 2 "$EZ" verify --path "$TMP/empty.json"
check verify-missing 2 "$EZ" verify --path "$TMP/missing.json"

# boxed-in start: no_solution, exit 3, and the file says so
python3 - "$TMP/boxed.json" <<'PY'
import json, math, sys
zones = [{"center": [0.35 * math.cos(i * math.pi / 24), 0.35 * math.sin(i * math.pi / 24)], "r_max": 0.15, "r_min": 0.149}
         for i in range(13)]
json.dump({"domain": {"x": [0, 1], "y": [0, 1]}, "vehicle": {"speed": 1.0, "turn_radius": 0.1},
           "start": [0, 0, 0], "goal": [1, 1, 0], "zones": zones}, open(sys.argv[1], "w"))
PY
check plan-boxed 3 "$EZ" plan --scenario "$TMP/boxed.json" --time 0.2 --output "$TMP/boxed_path.json"
grep -q '"no_solution"' "$TMP/boxed_path.json" && pass=$((pass + 1)) || { echo "FAIL boxed path file"; fail=$((fail + 1)); }

# compare: exit 0 with the real meshes, 4 when the meshes compared miss collisions (--meshes: a
# file's zone meshes, here those of smaller zones), 2 for bad input
check compare-ok 0 "$EZ" compare --states 1500 --motions 200 --max-error 1e-2,3e-3 --output "$TMP/cmp.json" -q
python3 - "$TMP/cmp.json" <<'PY' && pass=$((pass + 1)) || { echo "FAIL compare JSON fields"; fail=$((fail + 1)); }
import json, sys
d = json.load(open(sys.argv[1]))
assert [e["mesh"]["max_error"] for e in d["entries"]] == [1e-2, 3e-3]
for e in d["entries"]:
    assert set(e["mesh"]) >= {"max_error", "triangles", "build_s"}
    for k in ("states", "motions"):
        s = e[k]
        c = s["confusion"]
        assert c["both_free"] + c["both_hit"] + c["mesh_only"] + c["analytic_only"] == s["count"]
        assert c["analytic_only"] == 0 and s["analytic_only_cases"] == []
        assert s["max_mesh_only_clearance"] is None or s["max_mesh_only_clearance"] <= s["clearance_bound"]
        for ch in ("analytic", "mesh"):
            assert s["timing_ns"][ch]["median"] > 0 and s["timing_ns"][ch]["p95"] >= s["timing_ns"][ch]["median"]
assert d["entries"][0]["states"]["confusion"]["mesh_only"] > d["entries"][1]["states"]["confusion"]["mesh_only"]
assert d["exit_code"] == 0
PY
grep -q "both_free" "$TMP/out" && pass=$((pass + 1)) || { echo "FAIL compare table on stdout"; fail=$((fail + 1)); }
python3 - "$TMP/small.json" "$TMP/large.json" <<'PY'
import json, sys
for path, r in ((sys.argv[1], 0.15), (sys.argv[2], 0.18)):
    zones = [{"center": c, "r_max": r, "r_min": 0.02} for c in ([0.3, 0.35], [0.7, 0.65])]
    json.dump({"domain": {"x": [0, 1], "y": [0, 1]}, "vehicle": {"speed": 1.0, "turn_radius": 0.1},
               "start": [0.02, 0.02, 0], "goal": [0.98, 0.98, 0], "zones": zones}, open(path, "w"))
PY
check mesh-small 0 "$EZ" mesh --scenario "$TMP/small.json" --output "$TMP/small.obj" --max-error 1e-2
check compare-given-meshes 0 "$EZ" compare --scenario "$TMP/small.json" --meshes "$TMP/small.obj" --states 500 --motions 100 --max-error 1e-2 -q
check compare-smaller-meshes 4 "$EZ" compare --scenario "$TMP/large.json" --meshes "$TMP/small.obj" --states 500 --motions 100 --max-error 1e-2 --output "$TMP/cmp4.json" -q
grep -q "ANALYTIC-ONLY" "$TMP/out" && pass=$((pass + 1)) || { echo "FAIL compare-smaller-meshes lists no cases"; fail=$((fail + 1)); }
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); e=d["entries"][0]["states"]; assert e["confusion"]["analytic_only"]>0 and {"x","y","psi"} <= set(e["analytic_only_cases"][0]) and d["exit_code"]==4 and d["meshes"].endswith("small.obj")' "$TMP/cmp4.json" \
  && pass=$((pass + 1)) || { echo "FAIL compare-smaller-meshes JSON"; fail=$((fail + 1)); }
check compare-meshes-count 2 "$EZ" compare --meshes "$TMP/small.obj" --states 10 --motions 10 --max-error 1e-2
expect_in_err compare-meshes-count "no mesh 'ez_2' for zone 2"
check compare-meshes-missing 2 "$EZ" compare --scenario "$TMP/small.json" --meshes "$TMP/nope.obj" --states 10 --motions 10
check compare-meshes-as-output 2 "$EZ" compare --scenario "$TMP/small.json" --meshes "$TMP/small.obj" --output "$TMP/small.obj"
check compare-plan 0 "$EZ" compare --states 100 --motions 20 --max-error 1e-2 --plan --iterations 800 --runs 1 --output "$TMP/cmpp.json" -q
python3 -c 'import json,sys; p=json.load(open(sys.argv[1]))["plan"]; assert [c["checker"] for c in p["checkers"]]==["analytic","mesh"] and all(c["verification_failures"]==0 for c in p["checkers"])' "$TMP/cmpp.json" \
  && pass=$((pass + 1)) || { echo "FAIL compare --plan JSON"; fail=$((fail + 1)); }
check compare-bad-error-list 2 "$EZ" compare --max-error 1e-2,abc --output "$TMP/cmpbad.json"
check compare-empty-error-item 2 "$EZ" compare --max-error 1e-2,,1e-3
check compare-negative-error 2 "$EZ" compare --max-error -1e-3
check compare-tiny-error 2 "$EZ" compare --states 10 --motions 10 --max-error 1e-9 --output "$TMP/cmpbad.json"
check compare-negative-states 2 "$EZ" compare --states -5
check compare-bad-length 2 "$EZ" compare --max-length 0
check compare-no-test-hook 2 "$EZ" compare --states 10 --motions 10 --test-shrink-mesh 0.8
check compare-bad-runs 2 "$EZ" compare --plan --runs 0
check compare-bad-planner 2 "$EZ" compare --states 10 --motions 10 --max-error 1e-2 --plan --planner nosuch --time 0.05 --output "$TMP/cmpbad.json"
check compare-missing-scenario 2 "$EZ" compare --scenario "$TMP/nope.json"
expect_in_err compare-missing-scenario "nope.json"
check compare-missing-dir 2 "$EZ" compare --states 10 --motions 10 --output "$TMP/no/such/dir/r.json"
check compare-dir-output 2 "$EZ" compare --states 10 --motions 10 --output "$TMP"
[ ! -e "$TMP/cmpbad.json" ] && pass=$((pass + 1)) || { echo "FAIL compare report written on bad input"; fail=$((fail + 1)); }

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
