#!/usr/bin/env bash
# Every planner on three scenarios (the embedded default, a free goal heading, no zones), each
# with a time budget and with an iteration budget: the run must end with exit 0 (solved) or 3
# (no solution) within a small multiple of its budget, under a memory cap, and a solved path
# file must verify. Usage: test_cli_planners.sh EZLIFT DATA_DIR TIME_SCALE
# TIME_SCALE (1 plain, 6 under sanitizers) stretches the wall-clock limits only; the memory cap
# is set only when TIME_SCALE is 1 (AddressSanitizer reserves terabytes of address space).
set -uo pipefail
E=$1
DATA=$2
SCALE=${3:-1}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
bad() { echo "FAIL: $*" >&2; fail=1; }

# The planners, as the command line itself names them (its error for an unknown planner).
msg=$("$E" plan --planner no-such-planner --time 0.1 -q 2>&1 >/dev/null)
planners=$(sed -n 's/.*(known: \(.*\)).*/\1/p' <<<"$msg" | tr -d ',')
[ -n "$planners" ] || { echo "FAIL: no planner list in: $msg" >&2; exit 1; }
count=$(wc -w <<<"$planners")
[ "$count" -ge 11 ] || bad "only $count planners listed: $planners"

cat >"$T/no_zones.json" <<'JSON'
{"domain": {"x": [0, 1], "y": [0, 1]}, "vehicle": {"speed": 1, "turn_radius": 0.1},
 "start": [0, 0, 0], "goal": [1, 1, 0], "zones": []}
JSON
scenarios=(default "$DATA/example_free_goal_heading.json" "$T/no_zones.json")
# Budgets: the argument and the wall-clock limit (s) for the whole command at TIME_SCALE 1.
budgets=("--time 0.1:4" "--iterations 300:8")
memory_kb=$((3 * 1024 * 1024))

runs=0
for p in $planners; do
  for s in "${scenarios[@]}"; do
    scen=()
    [ "$s" = default ] || scen=(--scenario "$s")
    for b in "${budgets[@]}"; do
      arg=${b%%:*}
      limit=$(( ${b##*:} * SCALE ))
      out="$T/path.json"
      rm -f "$out"
      start=$EPOCHREALTIME
      (
        [ "$SCALE" = 1 ] && ulimit -v "$memory_kb"
        # SORRT*'s sampler leaks inside OMPL (tools/sanitizers/lsan.supp); under ASan the
        # suppression needs full malloc stacks (slower, so only for this planner).
        [ "$p" = sorrtstar ] && export ASAN_OPTIONS="${ASAN_OPTIONS:-}:fast_unwind_on_malloc=0"
        # shellcheck disable=SC2086
        exec timeout -s KILL "$limit" "$E" plan "${scen[@]}" --planner "$p" $arg --seed 3 -q --output "$out"
      ) 2>"$T/err"
      code=$?
      took=$(awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.2f", b - a }')
      runs=$((runs + 1))
      what="$p ${s##*/} $arg"
      if [ "$code" -ne 0 ] && [ "$code" -ne 3 ]; then
        bad "$what: exit $code after ${took}s (limit ${limit}s): $(head -c 300 "$T/err")"
        continue
      fi
      [ "$(wc -l <"$T/err")" -eq 0 ] || bad "$what: printed on stderr with -q: $(head -c 300 "$T/err")"
      [ -s "$out" ] || { bad "$what: no path file"; continue; }
      if [ "$code" -eq 0 ]; then
        "$E" verify "${scen[@]}" --path "$out" -q || bad "$what: the solved path does not verify"
      else
        grep -q '"status": *"no_solution"' "$out" || bad "$what: exit 3 but the file says otherwise"
      fi
    done
  done
done
# Regressions, each once defeating its budget or the process:
regression() {  # regression NAME LIMIT_S EXPECTED_CODES ARGS...: exit code in EXPECTED_CODES within LIMIT_S
  local name=$1 limit=$(( $2 * SCALE )) codes=$3 code
  shift 3
  (
    [ "$SCALE" = 1 ] && ulimit -v "$memory_kb"
    exec timeout -s KILL "$limit" "$E" plan "$@" -q --output "$T/reg.json"
  ) 2>"$T/err"
  code=$?
  [[ " $codes " == *" $code "* ]] || bad "$name: exit $code, expected one of $codes: $(head -c 300 "$T/err")"
}
# AIT* aborted on an OMPL assertion (SIGABRT, exit 134) on the default scenario.
regression aitstar-assertion 10 "0 3" --planner aitstar --iterations 500 --seed 1
regression aitstar-assertion-time 10 "0 3" --planner aitstar --time 0.2 --seed 1
# Start == goal: rrtconnect's trees never "reached" each other's coinciding roots (exit 3 at the
# budget), so a --threads portfolio ran out its whole budget for the empty path.
sed 's/"goal": \[[^]]*\]/"goal": [0.0, 0.0, 0.0]/' "$DATA/default_scenario.json" >"$T/same.json"
grep -q '"start": \[0.0, 0.0, 0.0\]' "$T/same.json" && grep -q '"goal": \[0.0, 0.0, 0.0\]' "$T/same.json" ||
  bad "start-equals-goal: the scenario was not made: $(head -c 300 "$T/same.json")"
regression start-equals-goal-rrtconnect 10 "0" --scenario "$T/same.json" --planner rrtconnect --iterations 5000
regression start-equals-goal-portfolio 2 "0" --scenario "$T/same.json" --threads 2 --time 4
# BIT* allocated a whole batch before looking at its budget (32 s, 6.8 GB): refused now.
regression bitstar-huge-batch 10 "2" --planner bitstar --time 0.2 --param samples_per_batch=1000000000
regression abitstar-huge-batch 10 "2" --planner abitstar --time 0.2 --param samples_per_batch=1000000000
# SORRT*'s ordered sampler spun once its solution was optimal (300 iterations took 30 s).
ASAN_OPTIONS="${ASAN_OPTIONS:-}:fast_unwind_on_malloc=0" \
  regression sorrtstar-optimal-spin 10 "0" --scenario "$T/no_zones.json" --planner sorrtstar --iterations 3000
# connect-rrtstar with a free goal heading ran 15 s and grew to 4.2 GB for --time 0.1.
regression connect-free-heading 5 "0 3" --scenario "$DATA/example_free_goal_heading.json" --planner connect-rrtstar --iterations 10

# connect-rrtstar's local optimisation of its seed paths ran without looking at the budget
# (1000 rounds over 65 seed paths: 30 s of a 0.5 s budget).
regression connect-perturbation-budget 5 "0 3" --planner connect-rrtstar --time 0.5 --param perturbation_rounds=1000 --param restarts=64
# hybrid-astar keyed its grid with 24-bit indices from the origin: a cell of 1e-10 LU, or
# coordinates past 2^23 cells (1.26e5 LU at the default cell), merged cells and it gave up at once.
regression hybrid-tiny-cell 20 "0" --planner hybrid-astar --param cell=1e-10 --time 1
cat >"$T/offset.json" <<'JSON'
{"domain": {"x": [125900, 125901], "y": [125900, 125901]}, "vehicle": {"speed": 1, "turn_radius": 0.1},
 "start": [125900.05, 125900.05, 0], "goal": [125900.95, 125900.95, 0], "zones": [{"center": [125900.5, 125900.5], "r_max": 0.15}]}
JSON
regression hybrid-offset-domain 20 "0" --scenario "$T/offset.json" --planner hybrid-astar --time 1

# ... and the same under compare --plan (its planning runs in a child process).
(
  [ "$SCALE" = 1 ] && ulimit -v "$memory_kb"
  exec timeout -s KILL $((20 * SCALE)) "$E" compare --scenario "$DATA/example_free_goal_heading.json" --plan \
    --planner connect-rrtstar --time 0.1 --states 50 --motions 50 --max-error 0.02 --output "$T/cmp.json" -q
) 2>"$T/err" || bad "compare --plan with a free goal heading: exit $?: $(head -c 300 "$T/err")"

# --threads (PlanOptions::threads): the plan without the flag is --threads 0, all hardware threads,
# the count its file records ("threads", absent for 1); 2 with --iterations gives the same path
# twice (one process each); 2 under a time budget a verified path; bad counts exit 2 with one line. The compared part of a path file: its length, checks and everything from
# "segments" on (the cost history and first_solution_s hold wall-clock times).
deterministic() { grep -E '^ "length"|"motions"|"states"' "$1"; sed -n '/"segments"/,$p' "$1"; }
threads_run() {  # threads_run OUT ARGS...: plan within 20 s, exit 0
  local out=$1 code
  shift
  timeout -s KILL $((20 * SCALE)) "$E" plan "$@" --seed 4 -q --output "$out" 2>"$T/err"
  code=$?
  [ "$code" -eq 0 ] || bad "plan $*: exit $code: $(head -c 300 "$T/err")"
}
threads_run "$T/t0.json" --iterations 400
threads_run "$T/tall.json" --iterations 400 --threads 0
recorded_threads=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1])).get("threads", 1))' "$T/t0.json")
threads_run "$T/tk.json" --iterations 400 --threads "$recorded_threads"
[ "$(deterministic "$T/t0.json")" = "$(deterministic "$T/tall.json")" ] || bad "the default is not --threads 0"
[ "$(deterministic "$T/t0.json")" = "$(deterministic "$T/tk.json")" ] || bad "the default is not --threads $recorded_threads"
python3 -c 'import json,os,sys; sys.exit(0 if json.load(open(sys.argv[1])).get("threads", 1) == min(256, len(os.sched_getaffinity(0))) else 1)' \
  "$T/t0.json" || bad "the default ran $recorded_threads searches, not one per CPU it may use"
# Under taskset to one CPU the default is one search (as --threads 1).
if command -v taskset >/dev/null 2>&1; then
  threads_run "$T/t1.json" --iterations 400 --threads 1
  timeout -s KILL $((20 * SCALE)) taskset -c 0 "$E" plan --iterations 400 --seed 4 -q --output "$T/tset.json" 2>"$T/err" ||
    bad "taskset -c 0 plan: exit $?: $(head -c 300 "$T/err")"
  [ "$(deterministic "$T/tset.json")" = "$(deterministic "$T/t1.json")" ] || bad "taskset -c 0: not the one-search plan"
fi
threads_run "$T/t2a.json" --iterations 400 --threads 2
threads_run "$T/t2b.json" --iterations 400 --threads 2
[ -n "$(deterministic "$T/t2a.json")" ] && [ "$(deterministic "$T/t2a.json")" = "$(deterministic "$T/t2b.json")" ] ||
  bad "--threads 2 --iterations 400 gave two different paths"
"$E" verify --path "$T/t2a.json" -q || bad "--threads 2 --iterations: the path does not verify"
threads_run "$T/t2t.json" --time 0.3 --threads 2 --scenario "$DATA/example_free_goal_heading.json"
"$E" verify --scenario "$DATA/example_free_goal_heading.json" --path "$T/t2t.json" -q ||
  bad "--threads 2 --time: the path does not verify"
threads_run "$T/t2r.json" --iterations 300 --threads 2 --planner rrtconnect
for a in "-1" "1000000000" "1.5" "two" "257" "2 --planner rrtstar" "3 --planner hybrid-astar"; do
  # shellcheck disable=SC2086
  timeout -s KILL $((10 * SCALE)) "$E" plan --iterations 50 --threads $a -q >/dev/null 2>"$T/err"
  code=$?
  [ "$code" -eq 2 ] || bad "--threads $a: exit $code, expected 2"
  [ "$(wc -l <"$T/err")" -eq 1 ] && grep -q -- "--threads" "$T/err" || bad "--threads $a: not one line naming --threads: $(head -c 300 "$T/err")"
done

# Threads the system will not start (1 GiB stacks under a 3 GiB address-space cap: the fourth
# fails) are the count's fault: exit 2 naming --threads, no path file (was exit 1, "internal
# error: Resource temporarily unavailable"). Not under ASan (no address-space cap there).
if [ "$SCALE" = 1 ]; then
  (
    ulimit -v "$memory_kb" && ulimit -s 1048576 || exit 99
    exec timeout -s KILL 20 "$E" plan --iterations 50 --threads 8 -q --output "$T/nothreads.json"
  ) 2>"$T/err"
  code=$?
  if [ "$code" -ne 99 ]; then
    [ "$code" -eq 2 ] && [ "$(wc -l <"$T/err")" -eq 1 ] && grep -q -- "--threads: could not start thread" "$T/err" ||
      bad "--threads beyond the system's limit: exit $code: $(head -c 300 "$T/err")"
    [ ! -e "$T/nothreads.json" ] || bad "--threads beyond the system's limit left a path file"
  fi
fi

echo "planners: $runs runs of $count planners"
exit "$fail"
