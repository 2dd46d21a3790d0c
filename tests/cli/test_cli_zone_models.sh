#!/usr/bin/env bash
# End-to-end: a scenario mixing cardioid, BEZ and table zones (tests/data/example_mixed_models.json)
# plans with the analytic and the mesh checker, verifies, meshes, compares (0 analytic-only
# hits), draws the figures and the viewer page; `generate --model bez` writes BEZ zones that read
# back; `montecarlo --model bez` runs a tiny study (ctest "cli_zone_models").
# Usage: test_cli_zone_models.sh EZLIFT_BINARY TEST_DATA_DIR
set -uo pipefail
EZ="$1"
DATA="$2"
S="$DATA/example_mixed_models.json"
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
    fail=$((fail + 1)); return 1
  fi
  pass=$((pass + 1))
}
ok() { if "$@"; then pass=$((pass + 1)); else echo "FAIL: $*"; fail=$((fail + 1)); fi; }

for checker in analytic mesh; do
  check "plan-$checker" 0 "$EZ" plan --scenario "$S" --checker "$checker" --iterations 3000 --seed 3 --output "$TMP/$checker.json" -q
  ok grep -q '"status": *"solved"' "$TMP/$checker.json"
  check "verify-$checker" 0 "$EZ" verify --scenario "$S" --path "$TMP/$checker.json"
done
# Every planner on the mixed scenario: solved (then verified) or no solution within the budget (3).
for planner in rrtstar informed-rrtstar sorrtstar bitstar abitstar aitstar fmtstar prmstar rrtconnect connect-rrtstar; do
  # SORRT*'s OMPL leak is suppressed by its full allocation stack (tools/sanitizers/lsan.supp),
  # which ASan's fast unwinder does not record (as in test_cli_planners.sh).
  opts="${ASAN_OPTIONS:-}"
  [ "$planner" = sorrtstar ] && opts="${opts}:fast_unwind_on_malloc=0"
  ASAN_OPTIONS="$opts" "$EZ" plan --scenario "$S" --planner "$planner" --iterations 800 --output "$TMP/pl.json" -q 2>"$TMP/err"
  code=$?
  if [ "$code" -eq 0 ]; then
    check "verify-$planner" 0 "$EZ" verify --scenario "$S" --path "$TMP/pl.json"
  elif [ "$code" -eq 3 ]; then pass=$((pass + 1)); else
    echo "FAIL plan-$planner: exit $code"; sed 's/^/  | /' "$TMP/err" | head -3; fail=$((fail + 1)); fi
done
check plan-hybrid 0 "$EZ" plan --scenario "$S" --planner hybrid-astar --time 1 --output "$TMP/hybrid.json" -q
check verify-hybrid 0 "$EZ" verify --scenario "$S" --path "$TMP/hybrid.json"
check mesh 0 "$EZ" mesh --scenario "$S" --output "$TMP/zones.obj" -q
ok test -s "$TMP/zones.obj"
check compare 0 "$EZ" compare --scenario "$S" --states 5000 --motions 1000 --max-error 1e-2,2e-3 --output "$TMP/cmp.json" -q
ok python3 - "$TMP/cmp.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["analytic_only_total"] == 0, r["analytic_only_total"]
PY
check figures 0 "$EZ" figures --scenario "$S" --path "$TMP/analytic.json" --out "$TMP/figs"
ok test -s "$TMP/figs/plan_view.svg"
ok test -s "$TMP/figs/lifted_view.png"
check view 0 "$EZ" view --scenario "$S" --path "$TMP/analytic.json" --output "$TMP/view.html"
ok grep -q '"model":"bez"' "$TMP/view.html"
ok grep -q '"model":"table"' "$TMP/view.html"

# generate --model bez: BEZ zones with the given parameters, readable by every command
check generate-bez 0 "$EZ" generate --zones 8 --seed 4 --model bez --pursuer-range 0.1 --speed-ratio 0.5 --capture-radius 0.02 --output "$TMP/bez.json" -q
ok python3 - "$TMP/bez.json" <<'PY'
import json, sys
z = json.load(open(sys.argv[1]))["zones"]
assert len(z) == 8 and all(q["model"] == "bez" and q["pursuer_range"] == 0.1 and q["speed_ratio"] == 0.5
                            and q["capture_radius"] == 0.02 for q in z), z
PY
check plan-generated-bez 0 "$EZ" plan --scenario "$TMP/bez.json" --planner rrtstar --iterations 2000 --output "$TMP/bezp.json" -q
check montecarlo-bez 0 "$EZ" montecarlo --zones 2 --scenarios 1 --budgets 0.2 --filter-budget 0.5 --model bez --capture-radius 0.02 --out "$TMP/mc" -q
ok grep -q '"zone_model": *"bez"' "$TMP/mc/protocol.json"

echo "cli_zone_models: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
