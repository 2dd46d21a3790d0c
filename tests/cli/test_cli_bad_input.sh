#!/usr/bin/env bash
# Bad input for every subcommand and option of the ezlift command line (ctest "cli_bad_input"):
# missing, unreadable, empty, wrong-type and special files (directory, FIFO, device), unwritable
# output locations, wrong extensions, huge N, degenerate geometry and absurd budgets. Each case
# must end with the documented exit code, a one-line "ezlift: ..." error (exit 2), no partial
# or temporary output file, and within a time limit (no hang).
# Usage: test_cli_bad_input.sh EZLIFT_BINARY TEST_DATA_DIR
#
# Unreadable and unwritable files: the suite runs as root in CI, and root ignores permission
# bits. When run as root, those cases run the binary as user "nobody" through setpriv (part of
# util-linux); without setpriv they are reported as skipped. Everything else is independent of
# the user.
set -uo pipefail
EZ="$1"
DATA="$2"
TMP=$(mktemp -d)
chmod 755 "$TMP"
trap 'rm -rf "$TMP"' EXIT
pass=0
fail=0
skip=0
LIMIT=60  # seconds: any case running longer is a hang

# run_case NAME EXPECTED_CODE COMMAND...: exit code, one-line error for exit 2, time limit.
run_case() {
  local name="$1" want="$2"
  shift 2
  timeout -k 5 "$LIMIT" "$@" >"$TMP/out" 2>"$TMP/err" </dev/null
  local got=$?
  if [ "$got" -eq 124 ] || [ "$got" -eq 137 ]; then
    echo "FAIL $name: no answer within ${LIMIT} s (hang)"; fail=$((fail + 1)); return 1
  fi
  if [ "$got" -ne "$want" ]; then
    echo "FAIL $name: exit $got, expected $want"; sed 's/^/  | /' "$TMP/err" | head -5
    fail=$((fail + 1)); return 1
  fi
  if [ "$want" -eq 2 ]; then
    local lines
    lines=$(wc -l <"$TMP/err")
    if [ "$lines" -ne 1 ] || ! grep -q '^ezlift: ' "$TMP/err"; then
      echo "FAIL $name: error is not one 'ezlift: ...' line ($lines lines)"; sed 's/^/  | /' "$TMP/err" | head -5
      fail=$((fail + 1)); return 1
    fi
  fi
  pass=$((pass + 1))
  return 0
}

# no_file NAME PATH: a failed run left neither the output nor a temporary file beside it.
no_file() {
  local dir base
  dir=$(dirname "$2"); base=$(basename "$2")
  if [ -e "$2" ] || ls -A "$dir" 2>/dev/null | grep -q "^\.${base}\.tmp\.\|^\.ezlift"; then
    echo "FAIL $1: output or temporary file left at $2"; ls -la "$dir" | sed 's/^/  | /'; fail=$((fail + 1))
  else
    pass=$((pass + 1))
  fi
}

expect_in_err() {  # expect_in_err NAME TEXT
  if grep -qF -- "$2" "$TMP/err"; then pass=$((pass + 1)); else
    echo "FAIL $1: stderr lacks '$2'"; sed 's/^/  | /' "$TMP/err" | head -5; fail=$((fail + 1)); fi
}

# "${NOBODY[@]}" CMD...: runs CMD as an unprivileged user when we are root.
NOBODY=()
can_drop=1
if [ "$(id -u)" -eq 0 ]; then
  if command -v setpriv >/dev/null; then NOBODY=(setpriv --reuid=65534 --regid=65534 --clear-groups); else can_drop=0; fi
fi

# ---- fixtures ----
OUT="$TMP/out_dir"          # where outputs go; checked for leftovers
mkdir -p "$OUT"
chmod 777 "$OUT"
mkfifo "$TMP/fifo"
: >"$TMP/empty.json"
echo 'this is not json' >"$TMP/garbage.json"
cp "$DATA/default_scenario.json" "$TMP/scenario.txt"          # right content, wrong extension
cp "$DATA/default_scenario.json" "$TMP/unreadable.json" && chmod 000 "$TMP/unreadable.json"
mkdir -p "$TMP/readonly" && chmod 555 "$TMP/readonly"
: >"$TMP/a_file"                                              # a file used as a directory
mkdir -p "$TMP/a_dir.obj"                                     # a directory with a mesh extension
good_path="$TMP/good_path.json"
"$EZ" plan --iterations 2000 --seed 2 --output "$good_path" -q || { echo "FAIL cannot make a path file"; exit 1; }
python3 - "$TMP" <<'PY'
import json, sys
t = sys.argv[1]
base = {"domain": {"x": [0, 1], "y": [0, 1]}, "vehicle": {"speed": 1.0, "turn_radius": 0.1},
        "start": [0, 0, 0], "goal": [1, 1, 0], "zones": []}
def put(name, **kw):
    d = json.loads(json.dumps(base)); d.update(kw); json.dump(d, open(f"{t}/{name}.json", "w"))
put("start_eq_goal", start=[0.5, 0.5, 1.0], goal=[0.5, 0.5, 1.0])
put("start_eq_goal_position", start=[0.5, 0.5, 0.0], goal=[0.5, 0.5, 3.14159])
put("zero_area", domain={"x": [0, 1], "y": [0.5, 0.5]}, start=[0, 0.5, 0], goal=[1, 0.5, 0])
put("r_max_zero", zones=[{"center": [0.5, 0.5], "r_max": 0.0}])
# zone models (issue 16): every new key's bad values, one file each (name -> zone)
bez = {"center": [0.5, 0.5], "model": "bez", "pursuer_range": 0.1, "speed_ratio": 0.5}
def bad_bez(**kw):
    z = dict(bez); z.update(kw); return [{k: v for k, v in z.items() if v is not None}]
models = {
    "bez_range_zero": bad_bez(pursuer_range=0.0), "bez_range_negative": bad_bez(pursuer_range=-1),
    "bez_range_missing": bad_bez(pursuer_range=None), "bez_range_string": bad_bez(pursuer_range="0.1"),
    "bez_ratio_one": bad_bez(speed_ratio=1.0), "bez_ratio_zero": bad_bez(speed_ratio=0.0),
    "bez_ratio_above": bad_bez(speed_ratio=2.5), "bez_ratio_missing": bad_bez(speed_ratio=None),
    "bez_capture_negative": bad_bez(capture_radius=-0.01), "bez_capture_null": bad_bez(capture_radius=[1]),
    "bez_with_r_max": bad_bez(r_max=0.15), "bez_overflow": bad_bez(pursuer_range=1.5e308),
    "table_empty": [{"center": [0.5, 0.5], "model": "table", "ranges": []}],
    "table_one": [{"center": [0.5, 0.5], "model": "table", "ranges": [0.1]}],
    "table_all_zero": [{"center": [0.5, 0.5], "model": "table", "ranges": [0, 0, 0]}],
    "table_negative": [{"center": [0.5, 0.5], "model": "table", "ranges": [0.1, -0.1]}],
    "table_not_array": [{"center": [0.5, 0.5], "model": "table", "ranges": 0.1}],
    "table_missing": [{"center": [0.5, 0.5], "model": "table"}],
    "table_with_speed_ratio": [{"center": [0.5, 0.5], "model": "table", "ranges": [1, 1], "speed_ratio": 0.5}],
    "cardioid_with_ranges": [{"center": [0.5, 0.5], "r_max": 0.1, "ranges": [1, 1]}],
    "model_unknown": [{"center": [0.5, 0.5], "model": "circle", "r_max": 0.1}],
}
for name, zones in models.items():
    put("model_" + name, zones=zones)
open(f"{t}/model_cases.txt", "w").write("\n".join(models) + "\n")
put("tiny_turn_radius", vehicle={"speed": 1.0, "turn_radius": 1e-310})
put("unplannable_turn_radius", vehicle={"speed": 1.0, "turn_radius": 1e-300})
put("huge_domain", domain={"x": [-1e300, 1e300], "y": [-1e300, 1e300]})
put("large_domain", domain={"x": [-1e100, 1e100], "y": [-1e100, 1e100]})
put("small_domain", domain={"x": [0, 1e-5], "y": [0, 1e-5]}, start=[0, 0, 0], goal=[1e-5, 1e-5, 0])
put("below_min_domain", domain={"x": [0, 1e-7], "y": [0, 1]}, start=[0, 0, 0], goal=[1e-7, 1, 0])
put("tiny_domain", domain={"x": [0, 1e-300], "y": [0, 1e-300]}, start=[0, 0, 0], goal=[1e-300, 1e-300, 0])
# 10^6 zones and 10^5 + 1 zones (over the 10^5 limit), written compactly (40 MB and 4 MB)
for name, n in (("million", 10**6), ("over_limit", 10**5 + 1)):
    with open(f"{t}/{name}.json", "w") as f:
        f.write('{"domain": {"x": [0, 1], "y": [0, 1]}, "vehicle": {"speed": 1, "turn_radius": 0.1},'
                '"start": [0, 0, 0], "goal": [1, 1, 0], "zones": [')
        f.write(",".join('{"center":[%.6f,0.5],"r_max":0.001}' % (i / n) for i in range(n)))
        f.write("]}")
PY
# an open (not closed) obstacle mesh and a closed cube
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' >"$TMP/open.obj"
printf 'not a mesh at all\n' >"$TMP/garbage.obj"
: >"$TMP/empty.obj"

# ---- every subcommand: scenario inputs ----
for sub in plan verify mesh; do
  extra=()
  case "$sub" in
    plan) extra=(--iterations 3000 --output "$OUT/p.json") ;;
    verify) extra=(--path "$good_path") ;;
    mesh) extra=(--output "$OUT/m.obj" --max-error 0.05) ;;
  esac
  run_case "$sub-scenario-missing" 2 "$EZ" "$sub" --scenario "$TMP/nope.json" "${extra[@]}"
  expect_in_err "$sub-scenario-missing" "nope.json"
  run_case "$sub-scenario-directory" 2 "$EZ" "$sub" --scenario "$TMP" "${extra[@]}"
  run_case "$sub-scenario-fifo" 2 "$EZ" "$sub" --scenario "$TMP/fifo" "${extra[@]}"
  run_case "$sub-scenario-empty" 2 "$EZ" "$sub" --scenario "$TMP/empty.json" "${extra[@]}"
  run_case "$sub-scenario-garbage" 2 "$EZ" "$sub" --scenario "$TMP/garbage.json" "${extra[@]}"
  run_case "$sub-scenario-dev-zero" 2 "$EZ" "$sub" --scenario /dev/zero "${extra[@]}"
  # 10^6 zones for plan (a 40 MB file), just over the 10^5 limit for the others (same loader)
  many="$TMP/over_limit.json"
  [ "$sub" = plan ] && many="$TMP/million.json"
  run_case "$sub-scenario-too-many-zones" 2 "$EZ" "$sub" --scenario "$many" "${extra[@]}"
  expect_in_err "$sub-scenario-too-many-zones" "too many zones"
  run_case "$sub-scenario-zero-area" 2 "$EZ" "$sub" --scenario "$TMP/zero_area.json" "${extra[@]}"
  run_case "$sub-scenario-r-max-zero" 2 "$EZ" "$sub" --scenario "$TMP/r_max_zero.json" "${extra[@]}"
  if [ "$can_drop" -eq 1 ]; then
    run_case "$sub-scenario-unreadable" 2 "${NOBODY[@]}" "$EZ" "$sub" --scenario "$TMP/unreadable.json" "${extra[@]}"
    expect_in_err "$sub-scenario-unreadable" "ermission denied"
  else
    skip=$((skip + 1))
  fi
  # Any extension is accepted for a scenario: the content decides.
  run_case "$sub-scenario-other-extension" 0 "$EZ" "$sub" --scenario "$TMP/scenario.txt" "${extra[@]}" -q
done
# Bad zone-model keys (issue 16): every subcommand that reads a scenario exits 2 with one line.
while read -r m; do
  run_case "plan-model-$m" 2 "$EZ" plan --scenario "$TMP/model_$m.json" --iterations 100 --output "$OUT/pm.json"
  expect_in_err "plan-model-$m" "zones[0]"
  run_case "mesh-model-$m" 2 "$EZ" mesh --scenario "$TMP/model_$m.json" --output "$OUT/mm.obj"
  run_case "verify-model-$m" 2 "$EZ" verify --scenario "$TMP/model_$m.json" --path "$good_path"
done <"$TMP/model_cases.txt"
no_file plan-model-bad "$OUT/pm.json"
no_file mesh-model-bad "$OUT/mm.obj"
# generate / montecarlo: the BEZ options
for args in "--model circle" "--model bez --speed-ratio 1" "--model bez --speed-ratio 0" "--model bez --speed-ratio -0.5" \
            "--model bez --pursuer-range 0" "--model bez --pursuer-range -1" "--model bez --capture-radius -0.1" \
            "--pursuer-range 0.1" "--speed-ratio 0.5" "--capture-radius 0.01" "--model bez --speed-ratio 0x1" \
            "--model bez --pursuer-range 1e400"; do
  # shellcheck disable=SC2086
  run_case "generate-$args" 2 "$EZ" generate --zones 4 $args --output "$OUT/g.json"
  # shellcheck disable=SC2086
  run_case "montecarlo-$args" 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 0.1 $args --out "$OUT/mc" --dry-run
done
no_file generate-model-bad "$OUT/g.json"
no_file plan-bad-scenarios "$OUT/p.json.never"
rm -f "$OUT"/p.json "$OUT"/m.obj

# ---- plan ----
P=(--iterations 200)
run_case plan-output-missing-dir 2 "$EZ" plan "${P[@]}" --output "$OUT/no/such/dir/p.json"
run_case plan-output-is-directory 2 "$EZ" plan "${P[@]}" --output "$OUT"
run_case plan-output-under-a-file 2 "$EZ" plan "${P[@]}" --output "$TMP/a_file/p.json"
if [ "$can_drop" -eq 1 ]; then
  run_case plan-output-unwritable 2 "${NOBODY[@]}" "$EZ" plan "${P[@]}" --output "$TMP/readonly/p.json"
  no_file plan-output-unwritable "$TMP/readonly/p.json"
else
  skip=$((skip + 1))
fi
run_case plan-output-dev-null 0 "$EZ" plan "${P[@]}" --output /dev/null -q
[ -c /dev/null ] && pass=$((pass + 1)) || { echo "FAIL /dev/null was replaced"; fail=$((fail + 1)); }
run_case plan-output-dev-stdout 0 "$EZ" plan "${P[@]}" --output /dev/stdout -q
grep -q '"status": "solved"' "$TMP/out" && pass=$((pass + 1)) || { echo "FAIL plan --output /dev/stdout"; fail=$((fail + 1)); }
run_case plan-output-fifo-without-reader 2 "$EZ" plan "${P[@]}" --output "$TMP/fifo"
run_case plan-mesh-output-bad-ext 2 "$EZ" plan "${P[@]}" --mesh-output "$OUT/m.xyz"
run_case plan-mesh-output-no-ext 2 "$EZ" plan "${P[@]}" --mesh-output "$OUT/m"
run_case plan-mesh-output-missing-dir 2 "$EZ" plan "${P[@]}" --mesh-output "$OUT/no/dir/m.obj"
run_case plan-mesh-output-is-directory 2 "$EZ" plan "${P[@]}" --mesh-output "$OUT/"
no_file plan-mesh-output "$OUT/m.xyz"
for t in 0 -1 1e9 nan inf -inf abc ""; do
  run_case "plan-time-$t" 2 "$EZ" plan --time "$t"
done
for k in 0 -1 1e9 1000000000 18446744073709551615 18446744073709551616 abc 1.5; do
  run_case "plan-iterations-$k" 2 "$EZ" plan --iterations "$k"
done
for s in -1 4294967296 abc; do
  run_case "plan-seed-$s" 2 "$EZ" plan --seed "$s" --iterations 100
done
# a budget too small to find anything: a correct "no solution" (exit 3), with the file saying so
run_case plan-time-tiny 3 "$EZ" plan --time 1e-320 --output "$OUT/tiny.json" -q
grep -q '"no_solution"' "$OUT/tiny.json" && pass=$((pass + 1)) || { echo "FAIL plan-time-tiny path file"; fail=$((fail + 1)); }
run_case plan-seed-max 0 "$EZ" plan --seed 4294967295 --iterations 500 -q
for e in 0 -1 nan inf 1e-9; do
  run_case "plan-max-error-$e" 2 "$EZ" plan --checker mesh --max-error "$e" --iterations 100
done
# A tolerance far too fine: the estimated ring size once overflowed to a negative count.
run_case plan-max-error-1e-300 2 "$EZ" plan --checker mesh --max-error 1e-300 --iterations 100
expect_in_err plan-max-error-1e-300 "ezlift: <argument>: --max-error: meshZone: max_error 1e-300 LU is too small"
expect_in_err plan-max-error-1e-300 "would need more than 1e15 vertices per ring"
# A tolerance far above the zones' size: the coarsest conservative mesh (8 vertices per ring),
# which still plans. Its vertices once moved out by max_error/1000: 1e9 swallowed the start, and
# 1e300 overflowed the triangles' areas ("triangle 0 is degenerate").
for e in 1e9 1e300; do
  run_case "plan-max-error-huge-$e" 0 "$EZ" plan --checker mesh --max-error "$e" --iterations 1500 -q
done
run_case plan-param-empty-name 2 "$EZ" plan --param =3 --iterations 100
run_case plan-param-unknown 2 "$EZ" plan --param no_such_param=1 --iterations 100
run_case plan-param-bad-value 2 "$EZ" plan --param range=abc --iterations 100
run_case plan-param-negative-range 2 "$EZ" plan --param range=-1 --iterations 100
run_case plan-param-nan-range 2 "$EZ" plan --param range=nan --iterations 100
run_case plan-planner-empty 2 "$EZ" plan --planner "" --iterations 100
# degenerate but valid geometry: a correct result
run_case plan-start-eq-goal 0 "$EZ" plan --scenario "$TMP/start_eq_goal.json" --iterations 100 --output "$OUT/sg.json" -q
run_case verify-start-eq-goal 0 "$EZ" verify --scenario "$TMP/start_eq_goal.json" --path "$OUT/sg.json" -q
run_case plan-start-eq-goal-position 0 "$EZ" plan --scenario "$TMP/start_eq_goal_position.json" --iterations 3000 --output "$OUT/sgp.json" -q
run_case verify-start-eq-goal-position 0 "$EZ" verify --scenario "$TMP/start_eq_goal_position.json" --path "$OUT/sgp.json" -q
run_case plan-large-domain 0 "$EZ" plan --scenario "$TMP/large_domain.json" --iterations 1000 -q
run_case plan-small-domain 3 "$EZ" plan --scenario "$TMP/small_domain.json" --iterations 500 -q
run_case plan-huge-domain 0 "$EZ" plan --scenario "$TMP/huge_domain.json" --iterations 500 -q
run_case plan-below-min-domain 2 "$EZ" plan --scenario "$TMP/below_min_domain.json" --iterations 500
run_case plan-tiny-domain 2 "$EZ" plan --scenario "$TMP/tiny_domain.json" --iterations 500
run_case plan-tiny-turn-radius 2 "$EZ" plan --scenario "$TMP/tiny_turn_radius.json" --iterations 500
# Normal, but planners' paths then missed the goal heading (exit 3 "path ends with heading 0.785"):
# refused as input instead.
run_case plan-unplannable-turn-radius 2 "$EZ" plan --scenario "$TMP/unplannable_turn_radius.json" --iterations 500
expect_in_err plan-unplannable-turn-radius "vehicle.turn_radius"
# An output that is the input: the scenario was replaced by the path file.
cp "$DATA/example_free_goal_heading.json" "$TMP/self.json"
run_case plan-output-is-scenario 2 "$EZ" plan --scenario "$TMP/self.json" --iterations 100 --output "$TMP/self.json"
expect_in_err plan-output-is-scenario "the same file as the input --scenario"
cmp -s "$DATA/example_free_goal_heading.json" "$TMP/self.json" || { echo "FAIL plan-output-is-scenario: the scenario was changed"; fail=$((fail + 1)); }
run_case mesh-output-is-obstacle 2 "$EZ" mesh --output "$TMP/open.obj" --obstacle "$TMP/open.obj" --max-error 0.05
# RRT*'s dependent sampling switches: OMPL printed an error and crashed (SIGSEGV) or ran on.
run_case plan-ordered-sampling-alone 2 "$EZ" plan --planner rrtstar --param ordered_sampling=1 --time 0.2 --output "$OUT/p.json"
run_case plan-pruned-measure 2 "$EZ" plan --param tree_pruning=1 --param pruned_measure=1 --time 0.2 --output "$OUT/p.json"
run_case plan-sampling-exclusive 2 "$EZ" plan --param informed_sampling=1 --param sample_rejection=1 --time 0.2 --output "$OUT/p.json"
# Budgets: both kinds at once (the time was silently ignored), hex, and 0 iterations.
run_case plan-time-and-iterations 2 "$EZ" plan --time 0.1 --iterations 10 --output "$OUT/p.json"
run_case plan-time-hex 2 "$EZ" plan --time 0x10 --output "$OUT/p.json"
run_case plan-iterations-zero 2 "$EZ" plan --iterations 0 --output "$OUT/p.json"
expect_in_err plan-iterations-zero "must be an integer in [1, 10000000]"
run_case compare-time-and-iterations 2 "$EZ" compare --plan --time 0.1 --iterations 10 --states 10 --motions 10
# A consistent combination in any order plans quietly.
run_case plan-pruned-measure-any-order 0 "$EZ" plan --planner rrtstar --param pruned_measure=1 --param tree_pruning=1 --param informed_sampling=1 --time 0.2 -q --output "$OUT/p.json"
[ -s "$TMP/err" ] && { echo "FAIL plan-pruned-measure-any-order: printed $(head -c 200 "$TMP/err")"; fail=$((fail + 1)); }
rm -f "$OUT"/*

# ---- verify ----
run_case verify-path-missing 2 "$EZ" verify --path "$TMP/nope.json"
run_case verify-path-directory 2 "$EZ" verify --path "$TMP"
run_case verify-path-fifo 2 "$EZ" verify --path "$TMP/fifo"
run_case verify-path-empty 2 "$EZ" verify --path "$TMP/empty.json"
run_case verify-path-garbage 2 "$EZ" verify --path "$TMP/garbage.json"
run_case verify-path-is-scenario 2 "$EZ" verify --path "$DATA/default_scenario.json"
run_case verify-path-dev-zero 2 "$EZ" verify --path /dev/zero
run_case verify-path-none 2 "$EZ" verify
if [ "$can_drop" -eq 1 ]; then
  cp "$good_path" "$TMP/unreadable_path.json" && chmod 000 "$TMP/unreadable_path.json"
  run_case verify-path-unreadable 2 "${NOBODY[@]}" "$EZ" verify --path "$TMP/unreadable_path.json"
else
  skip=$((skip + 1))
fi
cp "$good_path" "$TMP/path.txt"
run_case verify-path-other-extension 0 "$EZ" verify --path "$TMP/path.txt" -q
python3 - "$good_path" "$TMP" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); t = sys.argv[2]
def put(name, f):
    e = json.loads(json.dumps(d)); f(e); json.dump(e, open(f"{t}/{name}.json", "w"))
put("seg_huge", lambda e: e["segments"].__setitem__(0, {"turn": "S", "length": 1e300}))
put("seg_negative", lambda e: e["segments"].__setitem__(0, {"turn": "L", "length": -0.1}))
put("seg_many", lambda e: e.__setitem__("segments", [{"turn": "LR"[i % 2], "length": 0.3} for i in range(100000)]))
put("radius_zero", lambda e: e.__setitem__("turn_radius", 0))
put("radius_tiny", lambda e: e.__setitem__("turn_radius", 1e-310))
put("radius_huge", lambda e: e.__setitem__("turn_radius", 1e300))
put("radius_overflow", lambda e: e.__setitem__("turn_radius", 1.7e308))
put("start_elsewhere", lambda e: e.__setitem__("start", [0.5, 0.5, 0]))
PY
run_case verify-segment-huge 5 "$EZ" verify --path "$TMP/seg_huge.json"
run_case verify-segment-negative 2 "$EZ" verify --path "$TMP/seg_negative.json"
run_case verify-segments-many 5 "$EZ" verify --path "$TMP/seg_many.json"
run_case verify-radius-zero 2 "$EZ" verify --path "$TMP/radius_zero.json"
# a subnormal R (1/R overflows) is outside what the Dubins solver takes: bad input, not a bad path
run_case verify-radius-tiny 2 "$EZ" verify --path "$TMP/radius_tiny.json"
expect_in_err verify-radius-tiny "turn_radius"
run_case verify-radius-huge 5 "$EZ" verify --path "$TMP/radius_huge.json"
run_case verify-radius-overflow 2 "$EZ" verify --path "$TMP/radius_overflow.json"
run_case verify-start-elsewhere 5 "$EZ" verify --path "$TMP/start_elsewhere.json"

# ---- mesh ----
run_case mesh-output-none 2 "$EZ" mesh
run_case mesh-output-missing-dir 2 "$EZ" mesh --output "$OUT/no/dir/m.obj" --max-error 0.05
run_case mesh-output-is-directory 2 "$EZ" mesh --output "$OUT" --max-error 0.05
run_case mesh-output-dir-with-ext 2 "$EZ" mesh --output "$TMP/a_dir.obj" --max-error 0.05
run_case mesh-output-under-a-file 2 "$EZ" mesh --output "$TMP/a_file/m.obj" --max-error 0.05
run_case mesh-output-no-ext 2 "$EZ" mesh --output "$OUT/m" --max-error 0.05
run_case mesh-output-bad-ext 2 "$EZ" mesh --output "$OUT/m.json" --max-error 0.05
if [ "$can_drop" -eq 1 ]; then
  run_case mesh-output-unwritable 2 "${NOBODY[@]}" "$EZ" mesh --output "$TMP/readonly/m.glb" --max-error 0.05
  no_file mesh-output-unwritable "$TMP/readonly/m.glb"
else
  skip=$((skip + 1))
fi
for e in 0 -1 nan inf -inf 1e-7 abc; do
  run_case "mesh-max-error-$e" 2 "$EZ" mesh --output "$OUT/m.obj" --max-error "$e"
done
run_case mesh-max-error-huge 0 "$EZ" mesh --output "$OUT/huge_error.stl" --max-error 1e9 -q
run_case mesh-obstacle-missing 2 "$EZ" mesh --output "$OUT/m.obj" --max-error 0.05 --obstacle "$TMP/nope.obj"
run_case mesh-obstacle-directory 2 "$EZ" mesh --output "$OUT/m.obj" --max-error 0.05 --obstacle "$TMP"
run_case mesh-obstacle-fifo 2 "$EZ" mesh --output "$OUT/m.obj" --max-error 0.05 --obstacle "$TMP/fifo"
run_case mesh-obstacle-empty 2 "$EZ" mesh --output "$OUT/m.obj" --max-error 0.05 --obstacle "$TMP/empty.obj"
run_case mesh-obstacle-garbage 2 "$EZ" mesh --output "$OUT/m.obj" --max-error 0.05 --obstacle "$TMP/garbage.obj"
run_case mesh-obstacle-open 2 "$EZ" mesh --output "$OUT/m.obj" --max-error 0.05 --obstacle "$TMP/open.obj"
run_case mesh-obstacle-scenario-json 2 "$EZ" mesh --output "$OUT/m.obj" --max-error 0.05 --obstacle "$DATA/default_scenario.json"
if [ "$can_drop" -eq 1 ]; then
  cp "$TMP/open.obj" "$TMP/unreadable.obj" && chmod 000 "$TMP/unreadable.obj"
  run_case mesh-obstacle-unreadable 2 "${NOBODY[@]}" "$EZ" mesh --output "$OUT/m.obj" --max-error 0.05 --obstacle "$TMP/unreadable.obj"
else
  skip=$((skip + 1))
fi
no_file mesh-bad-input "$OUT/m.obj"

# ---- generate ----
for n in -1 100001 1000000 1000000000 99999999999999999999 abc 1.5 ""; do
  run_case "generate-zones-$n" 2 "$EZ" generate --zones "$n" --output "$OUT/g.json"
done
run_case generate-zones-none 2 "$EZ" generate
run_case generate-zones-0 0 "$EZ" generate --zones 0 --output "$OUT/g0.json" -q
run_case generate-zones-0-plans 0 "$EZ" plan --scenario "$OUT/g0.json" --iterations 500 -q
for s in -1 18446744073709551616 abc; do
  run_case "generate-seed-$s" 2 "$EZ" generate --zones 4 --seed "$s" --output "$OUT/g.json"
done
run_case generate-output-missing-dir 2 "$EZ" generate --zones 4 --output "$OUT/no/dir/g.json"
run_case generate-output-is-directory 2 "$EZ" generate --zones 4 --output "$OUT"
run_case generate-output-under-a-file 2 "$EZ" generate --zones 4 --output "$TMP/a_file/g.json"
if [ "$can_drop" -eq 1 ]; then
  run_case generate-output-unwritable 2 "${NOBODY[@]}" "$EZ" generate --zones 4 --output "$TMP/readonly/g.json"
  no_file generate-output-unwritable "$TMP/readonly/g.json"
else
  skip=$((skip + 1))
fi
no_file generate-bad-input "$OUT/g.json"
# the largest N the generator accepts, and the parser reads it back
run_case generate-zones-max 0 "$EZ" generate --zones 100000 --output "$OUT/g100k.json" -q
run_case generate-zones-max-reads 3 "$EZ" plan --scenario "$OUT/g100k.json" --iterations 1 --output "$OUT/p100k.json" -q
grep -q '"no_solution"' "$OUT/p100k.json" && pass=$((pass + 1)) || { echo "FAIL 10^5-zone path file"; fail=$((fail + 1)); }
# meshing 10^5 zones would need ~5.5e8 triangles (about 250 GB): refused before any meshing
run_case mesh-zones-max 2 "$EZ" mesh --scenario "$OUT/g100k.json" --output "$OUT/g100k.glb"
expect_in_err mesh-zones-max "triangles"
run_case plan-mesh-checker-zones-max 2 "$EZ" plan --scenario "$OUT/g100k.json" --checker mesh --iterations 1
run_case plan-mesh-output-zones-max 2 "$EZ" plan --scenario "$OUT/g100k.json" --iterations 1 --mesh-output "$OUT/g100k.obj"
no_file mesh-zones-max "$OUT/g100k.glb"
no_file plan-mesh-output-zones-max "$OUT/g100k.obj"

# ---- compare ----
C=(--states 50 --motions 50 --max-error 0.02)
run_case compare-scenario-missing 2 "$EZ" compare "${C[@]}" --scenario "$TMP/nope.json"
run_case compare-scenario-fifo 2 "$EZ" compare "${C[@]}" --scenario "$TMP/fifo"
run_case compare-scenario-empty 2 "$EZ" compare "${C[@]}" --scenario "$TMP/empty.json"
run_case compare-scenario-too-many-zones 2 "$EZ" compare "${C[@]}" --scenario "$TMP/over_limit.json"
run_case compare-output-missing-dir 2 "$EZ" compare "${C[@]}" --output "$OUT/no/dir/c.json"
run_case compare-output-is-directory 2 "$EZ" compare "${C[@]}" --output "$OUT"
for v in -1 abc "" nan 1e30; do
  run_case "compare-states-$v" 2 "$EZ" compare --states "$v" --motions 10 --max-error 0.02
  run_case "compare-motions-$v" 2 "$EZ" compare --states 10 --motions "$v" --max-error 0.02
done
for e in 0 -1 nan inf 1e-9 "0.01,abc" "" 0x1p-7 "0.01,,0.02"; do
  run_case "compare-max-error-$e" 2 "$EZ" compare --states 10 --motions 10 --max-error "$e"
done
for v in -1 nan inf 0; do
  run_case "compare-max-length-$v" 2 "$EZ" compare --states 10 --motions 10 --max-error 0.02 --max-length "$v"
done
for v in -0.5 1.5 nan; do
  run_case "compare-seam-fraction-$v" 2 "$EZ" compare --states 10 --motions 10 --max-error 0.02 --seam-fraction "$v"
done
run_case compare-plan-time-0 2 "$EZ" compare "${C[@]}" --plan --time 0
run_case compare-plan-time-huge 2 "$EZ" compare "${C[@]}" --plan --time 1e9
run_case compare-plan-iterations-neg 2 "$EZ" compare "${C[@]}" --plan --iterations -1
run_case compare-plan-iterations-huge 2 "$EZ" compare "${C[@]}" --plan --iterations 1000000000
run_case compare-plan-runs-0 2 "$EZ" compare "${C[@]}" --plan --runs 0 --iterations 100
run_case compare-plan-bad-planner 2 "$EZ" compare "${C[@]}" --plan --planner nosuch --iterations 100
run_case compare-zero-queries 0 "$EZ" compare --states 0 --motions 0 --max-error 0.02 --output "$OUT/c0.json" -q
no_file compare-bad-input "$OUT/c.json"

# ---- montecarlo ----
run_case montecarlo-no-out 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 0.1
run_case montecarlo-out-under-a-file 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 100 --iterations --out "$TMP/a_file/study"
for z in -1 1000001 abc "" 4,4; do
  run_case "montecarlo-zones-$z" 2 "$EZ" montecarlo --zones "$z" --scenarios 1 --budgets 0.1 --dry-run --out "$OUT/mc"
done
for b in 0 -1 nan inf 1e9 abc; do
  run_case "montecarlo-budget-$b" 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets "$b" --dry-run --out "$OUT/mc"
done
for m in 0 -1 abc 1000000000; do
  run_case "montecarlo-scenarios-$m" 2 "$EZ" montecarlo --zones 4 --scenarios "$m" --budgets 0.1 --dry-run --out "$OUT/mc"
done
for j in 0 -1 abc 100000; do
  run_case "montecarlo-jobs-$j" 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 0.1 --jobs "$j" --dry-run --out "$OUT/mc"
done
for sh in 1/1 -1/2 a/b 2 0/0; do
  run_case "montecarlo-shard-$sh" 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 0.1 --shard "$sh" --dry-run --out "$OUT/mc"
done
run_case montecarlo-bad-planner 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 0.1 --planners nosuch --dry-run --out "$OUT/mc"
run_case montecarlo-bad-checker 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 0.1 --checkers magic --dry-run --out "$OUT/mc"
run_case montecarlo-summary-missing 2 "$EZ" montecarlo summary "$TMP/nope"
run_case montecarlo-summary-file 2 "$EZ" montecarlo summary "$TMP/a_file"
run_case montecarlo-summary-empty-dir 2 "$EZ" montecarlo summary "$TMP/readonly"
run_case montecarlo-merge-missing 2 "$EZ" montecarlo merge --out "$OUT/merged" "$TMP/nope1" "$TMP/nope2"

# ---- figures ----
run_case figures-no-out 2 "$EZ" figures --path "$good_path"
run_case figures-path-missing 2 "$EZ" figures --path "$TMP/nope.json" --out "$OUT/figs"
run_case figures-path-garbage 2 "$EZ" figures --path "$TMP/garbage.json" --out "$OUT/figs"
run_case figures-path-fifo 2 "$EZ" figures --path "$TMP/fifo" --out "$OUT/figs"
run_case figures-scenario-empty 2 "$EZ" figures --scenario "$TMP/empty.json" --path "$good_path" --out "$OUT/figs"
run_case figures-out-under-a-file 2 "$EZ" figures --path "$good_path" --out "$TMP/a_file/figs"
run_case figures-montecarlo-missing 2 "$EZ" figures --montecarlo "$TMP/nope" --out "$OUT/figs"
run_case figures-mesh-garbage 2 "$EZ" figures --path "$good_path" --mesh "$TMP/garbage.obj" --out "$OUT/figs"
for e in 0 -1 nan 1e-9; do
  run_case "figures-mesh-max-error-$e" 2 "$EZ" figures --path "$good_path" --mesh-max-error "$e" --out "$OUT/figs"
done

# ---- sample ----
run_case sample-path-missing 2 "$EZ" sample --path "$TMP/nope.json" --count 3
run_case sample-path-fifo 2 "$EZ" sample --path "$TMP/fifo" --count 3
run_case sample-path-empty 2 "$EZ" sample --path "$TMP/empty.json" --count 3
for k in 0 -1 abc 1000000000000; do
  run_case "sample-count-$k" 2 "$EZ" sample --path "$good_path" --count "$k"
done
for t in nan inf -1 abc ""; do
  run_case "sample-times-$t" 2 "$EZ" sample --path "$good_path" --times "$t"
done
run_case sample-output-missing-dir 2 "$EZ" sample --path "$good_path" --count 3 --output "$OUT/no/dir/s.csv"
run_case sample-output-is-directory 2 "$EZ" sample --path "$good_path" --count 3 --output "$OUT"
run_case sample-ok 0 "$EZ" sample --path "$good_path" --count 3 --output "$OUT/s.csv" -q

echo "$pass passed, $fail failed, $skip skipped"
[ "$fail" -eq 0 ]
