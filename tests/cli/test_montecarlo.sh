#!/usr/bin/env bash
# End-to-end tests of `ezlift montecarlo` with iteration budgets (deterministic): determinism
# across --jobs, one anytime run == separate `ezlift plan` runs per budget, SIGKILL + resume,
# shard + merge == single run, summary outputs, bad input (one-line errors, exit 2).
# Usage: test_montecarlo.sh EZLIFT_BINARY
set -uo pipefail
EZ="$1"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL $*"; fail=$((fail + 1)); }

# The study used throughout: 2 x 2 scenarios, 2 planners, 2 checkers; the paper's feasibility
# (the reference run decides) with plain RRT* and a tiny reference budget leaves some scenarios
# infeasible (recorded as such).
PROTO=(--zones 4,8 --scenarios 2 --budgets 100,300 --iterations --filter-budget 150 --filter-planner rrtstar
       --feasibility reference --planners rrtstar,rrtstar+discrete --checkers analytic,mesh --max-error 1e-2)

COMPARE="$(dirname "$0")/compare_studies.py"

run() {  # run NAME EXPECTED_CODE COMMAND...
  local name="$1" want="$2"
  shift 2
  "$@" >"$TMP/out" 2>"$TMP/err"
  local got=$?
  if [ "$got" -ne "$want" ]; then bad "$name: exit $got, expected $want"; sed 's/^/  | /' "$TMP/err" | head -5; return 1; fi
  if [ "$want" -eq 2 ] && [ "$(wc -l <"$TMP/err")" -ne 1 ]; then
    bad "$name: error is not one line"; sed 's/^/  | /' "$TMP/err" | head -5; return 1
  fi
  ok
}

# ---- a reference run (2 jobs) and the same study again (1 job): identical results ----
run study-jobs2 0 "$EZ" montecarlo "${PROTO[@]}" --out "$TMP/a" --jobs 2
grep -q "16/16 trials" "$TMP/err" && ok || bad "study-jobs2: no final progress line"
run study-jobs1 0 "$EZ" montecarlo "${PROTO[@]}" --out "$TMP/b" --jobs 1 --quiet
[ -s "$TMP/err" ] && bad "--quiet printed on stderr" || ok
python3 "$COMPARE" "$TMP/a" "$TMP/b" >/dev/null && ok || bad "determinism: jobs 2 vs jobs 1"
[ "$(wc -l <"$TMP/a/trials.jsonl")" -eq 16 ] && ok || bad "expected 16 trial lines"
grep -q '"feasible":false' "$TMP/a/trials.jsonl" && ok || bad "no infeasible scenario recorded"
# Resuming a finished study runs nothing.
run study-resume-finished 0 "$EZ" montecarlo "${PROTO[@]}" --out "$TMP/a"
grep -q "(0 now, 16 from earlier runs; 0 reference runs" "$TMP/err" && ok || bad "finished study re-ran trials: $(cat "$TMP/err")"

# ---- --reference-runs-only: the reference runs now, the trials on a later run ----
run study-references-only 0 "$EZ" montecarlo "${PROTO[@]}" --out "$TMP/ref" --reference-runs-only
[ "$(wc -l <"$TMP/ref/filter.jsonl")" -eq 4 ] && ok || bad "references-only: expected 4 reference runs"
grep -q "trials deferred (--reference-runs-only)" "$TMP/err" && ok || bad "references-only: no deferred line: $(cat "$TMP/err")"
grep -q '"planned":true' "$TMP/ref/trials.jsonl" 2>/dev/null && bad "references-only: a trial was planned" || ok
run study-references-then-trials 0 "$EZ" montecarlo "${PROTO[@]}" --out "$TMP/ref" --quiet
python3 "$COMPARE" "$TMP/a" "$TMP/ref" >/dev/null && ok || bad "references-only then trials differs from one run"

# ---- the default feasibility: a scenario any trial solves counts, though the reference run missed it ----
run study-any-solved 0 "$EZ" montecarlo --zones 4 --scenarios 2 --budgets 2000 --iterations --filter-budget 1 \
  --planners connect-rrtstar --checkers analytic --out "$TMP/any" --quiet
python3 - "$TMP/any/trials.jsonl" <<'EOF' && ok || bad "any-solved: trials of reference-infeasible scenarios not planned or not solved"
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
assert len(lines) == 2 and all(not j["feasible"] and j["planned"] and j["budgets"]["2000"]["solved"] for j in lines), lines
EOF
run summary-any-solved 0 "$EZ" montecarlo summary "$TMP/any"
grep -q "2 of 2 decided scenarios feasible" "$TMP/out" && ok || bad "any-solved summary: $(grep 'decided' "$TMP/out")"
run bad-feasibility 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 10 --iterations --planners rrtstar \
  --checkers analytic --feasibility sometimes --out "$TMP/badf"

# ---- --threads: a study dimension (1 and 2 searches per trial side by side), resume, refusals ----
THR=(--zones 4 --scenarios 2 --budgets 200,400 --iterations --filter-budget 300 --filter-planner rrtconnect
     --planners rrtconnect,connect-rrtstar --checkers analytic)
run threads-study 0 "$EZ" montecarlo "${THR[@]}" --threads 1,2 --out "$TMP/thr" --jobs 2 --quiet
python3 - "$TMP/thr" <<'EOF' && ok || bad "threads-study: records or protocol.json"
import json, sys
d = sys.argv[1]
assert json.load(open(d + "/protocol.json"))["protocol"]["threads"] == [1, 2]
lines = [json.loads(l) for l in open(d + "/trials.jsonl")]
assert len(lines) == 8, len(lines)
assert sorted(j.get("threads", 1) for j in lines) == [1] * 4 + [2] * 4, lines
assert all(j["error"] == "" for j in lines), lines
EOF
run threads-resume-same 0 "$EZ" montecarlo "${THR[@]}" --threads 1,2 --out "$TMP/thr"
grep -q "(0 now, 8 from earlier runs" "$TMP/err" && ok || bad "threads-resume-same: $(cat "$TMP/err")"
run threads-resume-other 2 "$EZ" montecarlo "${THR[@]}" --threads 2 --out "$TMP/thr"
grep -q "threads" "$TMP/err" && ok || bad "threads-resume-other message: $(cat "$TMP/err")"
run threads-resume-default 2 "$EZ" montecarlo "${THR[@]}" --out "$TMP/thr"
# (The summary's PLANNER:tK rows, CSV and OMPL names: MonteCarloStudy.ThreadCountsRunSideBySide...;
# a CLI summary here would add 2 s of plotting.)
# A study made before --threads existed (no key, no field) resumes unchanged with --threads 1 only.
grep -q threads "$TMP/any/protocol.json" "$TMP/any/trials.jsonl" && bad "threads written for a 1-thread study" || ok
run threads-old-resume 0 "$EZ" montecarlo --zones 4 --scenarios 2 --budgets 2000 --iterations --filter-budget 1 \
  --planners connect-rrtstar --checkers analytic --threads 1 --out "$TMP/any"
grep -q "(0 now, 2 from earlier runs" "$TMP/err" && ok || bad "threads-old-resume: $(cat "$TMP/err")"
run threads-old-other 2 "$EZ" montecarlo --zones 4 --scenarios 2 --budgets 2000 --iterations --filter-budget 1 \
  --planners connect-rrtstar --checkers analytic --threads 1,2 --out "$TMP/any"
# 0 = all hardware threads, resolved when the study is created (protocol.json and records hold the count).
run threads-zero 0 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 100 --iterations --filter-budget 100 \
  --planners rrtconnect --filter-planner rrtconnect --threads 0 --out "$TMP/thr0" --quiet
python3 - "$TMP/thr0" <<'EOF' && ok || bad "threads-zero: not resolved"
import json, sys
d = sys.argv[1]
k = json.load(open(d + "/protocol.json"))["protocol"].get("threads", [1])
assert len(k) == 1 and k[0] >= 1, k
assert all(json.loads(l).get("threads", 1) == k[0] for l in open(d + "/trials.jsonl"))
EOF
for v in -1 257 x "" 1,1 2.5; do
  run "threads-bad-[$v]" 2 "$EZ" montecarlo "${THR[@]}" --threads "$v" --out "$TMP/thrbad"
  grep -q -- "--threads" "$TMP/err" && ok || bad "threads-bad-[$v]: $(cat "$TMP/err")"
done
run threads-rrtstar 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 100 --iterations --planners rrtconnect,rrtstar \
  --threads 1,2 --out "$TMP/thrbad"
grep -q -- "--threads.*--planners has 'rrtstar'" "$TMP/err" && ok || bad "threads-rrtstar message: $(cat "$TMP/err")"
[ -e "$TMP/thrbad" ] && bad "a refused --threads created its directory" || ok

# ---- one anytime run == a separate run per budget (prefix property, same seed) ----
python3 - "$TMP/a/trials.jsonl" >"$TMP/pick" <<'EOF'
import json, sys
for l in open(sys.argv[1]):
    j = json.loads(l)
    if j["planner"] == "rrtstar" and j["checker"] == "analytic" and j["planned"] and j["budgets"]["100"]["solved"]:
        print(j["zones"], j["scenario_seed"], j["seed"], j["budgets"]["100"]["length"], j["budgets"]["300"]["length"]); break
EOF
if read -r N SSEED PSEED L100 L300 <"$TMP/pick"; then
  "$EZ" generate --zones "$N" --seed "$SSEED" --output "$TMP/s.json" --quiet
  for b in 100 300; do
    "$EZ" plan --scenario "$TMP/s.json" --planner rrtstar --iterations $b --seed "$PSEED" --output "$TMP/p$b.json" --quiet
  done
  python3 - "$TMP/p100.json" "$TMP/p300.json" "$L100" "$L300" <<'EOF' && ok || bad "one-run budgets differ from separate runs"
import json, sys
for f, want in ((sys.argv[1], float(sys.argv[3])), (sys.argv[2], float(sys.argv[4]))):
    got = json.load(open(f))["length"]
    assert abs(got - want) < 1e-12, (f, got, want)
EOF
else
  bad "no solved rrtstar trial at 100 iterations to compare"
fi

# ---- SIGKILL mid-run, a torn last line, restart: the same trials, none twice ----
"$EZ" montecarlo "${PROTO[@]}" --out "$TMP/k" --jobs 2 --quiet &
pid=$!
for _ in $(seq 1 600); do
  [ -f "$TMP/k/trials.jsonl" ] && [ "$(wc -l <"$TMP/k/trials.jsonl")" -ge 4 ] && break
  sleep 0.05
done
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
before=$(wc -l <"$TMP/k/trials.jsonl")
[ "$before" -lt 16 ] && ok || bad "kill came too late ($before lines)"
printf '{"zones":4,"scenario":1,"scen' >>"$TMP/k/trials.jsonl"   # as if killed inside a write
run study-resume 0 "$EZ" montecarlo "${PROTO[@]}" --out "$TMP/k" --jobs 2
python3 "$COMPARE" "$TMP/a" "$TMP/k" >/dev/null && ok || bad "kill-and-resume differs from the uninterrupted run: $(python3 "$COMPARE" "$TMP/a" "$TMP/k" 2>&1)"

# ---- shards + merge == single run ----
for i in 0 1 2; do run "shard-$i" 0 "$EZ" montecarlo "${PROTO[@]}" --out "$TMP/s$i" --shard $i/3 --quiet; done
run merge 0 "$EZ" montecarlo merge --out "$TMP/m" "$TMP/s0" "$TMP/s1" "$TMP/s2"
grep -q "16 of 16 trials" "$TMP/err" && ok || bad "merge report: $(cat "$TMP/err")"
python3 "$COMPARE" "$TMP/a" "$TMP/m" >/dev/null && ok || bad "shard+merge differs from the single run: $(python3 "$COMPARE" "$TMP/a" "$TMP/m" 2>&1)"
run merge-incomplete 0 "$EZ" montecarlo merge --out "$TMP/m2" "$TMP/s0" "$TMP/s2"
grep -q "shards 1/3 missing" "$TMP/err" && ok || bad "incomplete merge not reported"

# ---- summary ----
run summary 0 "$EZ" montecarlo summary "$TMP/a"
grep -q "^N = 8" "$TMP/out" && grep -q "85.4-99.0" "$TMP/out" && ok || bad "summary table"
[ "$(wc -l <"$TMP/a/summary.csv")" -eq 17 ] && ok || bad "summary.csv rows: $(wc -l <"$TMP/a/summary.csv")"
[ -f "$TMP/a/ompl/N4_budget100.log" ] && ok || bad "no OMPL log"
if command -v ompl_benchmark_statistics >/dev/null; then
  python3 -c "import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); n=c.execute('select count(*) from runs').fetchone()[0]; sys.exit(0 if n > 0 else 1)" \
    "$TMP/a/benchmark.db" && ok || bad "benchmark.db has no runs"
fi

if /usr/bin/python3 -c 'import matplotlib, numpy' 2>/dev/null; then
  [ -s "$TMP/a/figures/montecarlo.png" ] && [ -s "$TMP/a/figures/montecarlo.svg" ] && ok || bad "summary drew no Monte Carlo plots"
fi

# ---- planner configurations: NAME:KEY=VALUE, each trial planned as `ezlift plan --param` would ----
run study-configurations 0 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 300 --iterations --filter-budget 300 \
  --planners rrtconnect,rrtconnect:range=0.05:restart_after=0 --checkers analytic --out "$TMP/cfg" --quiet
python3 - "$TMP/cfg/trials.jsonl" > "$TMP/cfg_seed" <<'EOF' && ok || bad "configurations: trial lines"
import json, sys
lines = {j["planner"]: j for j in map(json.loads, open(sys.argv[1]))}
assert sorted(lines) == ["rrtconnect", "rrtconnect:range=0.05:restart_after=0"], lines
print(lines["rrtconnect"]["scenario_seed"], lines["rrtconnect"]["seed"],
      lines["rrtconnect:range=0.05:restart_after=0"]["budgets"]["300"].get("length", "none"))
EOF
read -r cfg_scen cfg_seed cfg_len < "$TMP/cfg_seed"
"$EZ" generate --zones 4 --seed "$cfg_scen" --output "$TMP/cfg_scen.json" -q
"$EZ" plan --scenario "$TMP/cfg_scen.json" --planner rrtconnect --param range=0.05 --param restart_after=0 \
  --iterations 300 --seed "$cfg_seed" --output "$TMP/cfg_plan.json" -q
cfg_plan_len=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1])).get("length", "none"))' "$TMP/cfg_plan.json" 2>/dev/null || echo none)
[ "$cfg_len" = "$cfg_plan_len" ] && ok || bad "configuration trial length $cfg_len != plan --param's $cfg_plan_len"
run summary-configurations 0 "$EZ" montecarlo summary "$TMP/cfg"
grep -q "rrtconnect:range=0.05:restart_after=0" "$TMP/out" && ok || bad "summary has no row of the configuration"
run bad-configuration-key 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 1 --planners rrtconnect:warp=1 --out "$TMP/x5"
grep -q -- "--planners.*no parameter 'warp'" "$TMP/err" && ok || bad "bad-configuration-key message: $(cat "$TMP/err")"
[ -e "$TMP/x5" ] && bad "bad-configuration-key created its directory" || ok
# --dry-run refuses what the real run would refuse: another protocol in an existing study.
run dry-run-other-protocol 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 300 --iterations --filter-budget 300 \
  --planners rrtconnect --checkers analytic --out "$TMP/cfg" --dry-run
grep -q "protocol.planners" "$TMP/err" && ok || bad "dry-run-other-protocol message: $(cat "$TMP/err")"
run dry-run-same-protocol 0 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 300 --iterations --filter-budget 300 \
  --planners rrtconnect,rrtconnect:range=0.05:restart_after=0 --checkers analytic --out "$TMP/cfg" --dry-run
run bad-configuration-value 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 1 --planners rrtconnect:range=-1 --out "$TMP/x5"
run bad-configuration-form 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 1 --planners rrtconnect:range --out "$TMP/x5"

# ---- bad input: one line, exit 2, nothing run ----
run bad-planner 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 1 --planners rrtstar,warp --out "$TMP/x1"
[ -e "$TMP/x1" ] && bad "bad-planner created its directory" || ok
run bad-shard 2 "$EZ" montecarlo "${PROTO[@]}" --out "$TMP/x2" --shard 3/3
run bad-shard-text 2 "$EZ" montecarlo "${PROTO[@]}" --out "$TMP/x2" --shard one/two
run bad-budget 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 0.1,-2 --out "$TMP/x3"
run bad-iter-budget 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 0.5 --iterations --out "$TMP/x3"
run bad-checker 2 "$EZ" montecarlo --zones 4 --scenarios 1 --budgets 1 --checkers fcl --out "$TMP/x3"
run bad-jobs 2 "$EZ" montecarlo "${PROTO[@]}" --out "$TMP/x4" --jobs 0
run no-out 2 "$EZ" montecarlo "${PROTO[@]}"
run mixed-resume 2 "$EZ" montecarlo --zones 4,8 --scenarios 3 --budgets 100,300 --iterations --filter-budget 150 --filter-planner rrtstar --feasibility reference \
  --planners rrtstar,rrtstar+discrete --checkers analytic,mesh --max-error 1e-2 --out "$TMP/a"
grep -q "protocol.scenarios" "$TMP/err" && ok || bad "mixed resume message: $(cat "$TMP/err")"
run mixed-shard-resume 2 "$EZ" montecarlo "${PROTO[@]}" --out "$TMP/s0" --shard 1/3
"$EZ" montecarlo --zones 4 --scenarios 1 --budgets 100 --iterations --filter-budget 150 --out "$TMP/other" --quiet
run mixed-merge 2 "$EZ" montecarlo merge --out "$TMP/m3" "$TMP/s0" "$TMP/other"
run duplicate-shard-merge 2 "$EZ" montecarlo merge --out "$TMP/m4" "$TMP/s0" "$TMP/s0"
cp -r "$TMP/a" "$TMP/corrupt"
echo '{"format": "ezlift-montecarlo/1", "protocol": {"zones": "four"}' >"$TMP/corrupt/protocol.json"
run corrupt-protocol 2 "$EZ" montecarlo summary "$TMP/corrupt"
run corrupt-protocol-resume 2 "$EZ" montecarlo "${PROTO[@]}" --out "$TMP/corrupt"
cp -r "$TMP/a" "$TMP/damaged"
sed -i '3s/.*/garbage/' "$TMP/damaged/trials.jsonl"
run damaged-trials 2 "$EZ" montecarlo "${PROTO[@]}" --out "$TMP/damaged"
run summary-missing 2 "$EZ" montecarlo summary "$TMP/nowhere"
run merge-no-dirs 2 "$EZ" montecarlo merge --out "$TMP/m5"
# ---- issue 21 (11): records no run of the protocol writes are refused by summary and resume ----
# (file, line and field named; exit 2). A torn last line stays tolerated (study-resume above).
python3 - "$TMP/a" "$TMP" <<'PY'
import json, os, shutil, sys
src, tmp = sys.argv[1], sys.argv[2]
lines = open(src + "/trials.jsonl").read().splitlines()
solved = next(i for i, l in enumerate(lines) if json.loads(l)["budgets"]["100"]["solved"])
def variant(name, edit):
    d = os.path.join(tmp, name)
    shutil.copytree(src, d)
    open(d + "/trials.jsonl", "w").write("\n".join(edit(list(lines))) + "\n")
def dup(ls): return ls + [ls[0]]
def scen77(ls):
    j = json.loads(ls[0]); j["scenario"] = 77; ls[0] = json.dumps(j); return ls
def neglen(ls):
    j = json.loads(ls[solved]); j["budgets"]["100"]["length"] = -5; ls[solved] = json.dumps(j); return ls
variant("rec_dup", dup); variant("rec_scen77", scen77); variant("rec_neglen", neglen)
open(tmp + "/neglen_line", "w").write(str(solved + 1))
PY
for v in dup:"line 17: (record)" scen77:"line 1: scenario" neglen:"line $(cat "$TMP/neglen_line"): budgets.100.length"; do
  name=${v%%:*} want=${v#*:}
  before=$(md5sum <"$TMP/rec_$name/trials.jsonl")
  run "records-$name-summary" 2 "$EZ" montecarlo summary "$TMP/rec_$name"
  grep -qF "rec_$name/trials.jsonl: $want" "$TMP/err" && ok || bad "records-$name-summary: $(cat "$TMP/err")"
  run "records-$name-resume" 2 "$EZ" montecarlo "${PROTO[@]}" --out "$TMP/rec_$name"
  grep -qF "rec_$name/trials.jsonl: $want" "$TMP/err" && ok || bad "records-$name-resume: $(cat "$TMP/err")"
  [ "$(md5sum <"$TMP/rec_$name/trials.jsonl")" = "$before" ] && ok || bad "records-$name: the refused resume changed trials.jsonl"
done

# ---- issue 21 (4): one run per directory at a time; the lock comes before any write ----
SMALL=(--scenarios 2 --budgets 100 --iterations --filter-budget 150 --planners rrtstar --checkers analytic)
mkdir -p "$TMP/locked"
# Another process holds DIR/lock (flock(1)): another protocol and the same one are both refused
# at once, and nothing is written.
run lock-other-protocol 2 flock -n "$TMP/locked/lock" "$EZ" montecarlo --zones 8 "${SMALL[@]}" --out "$TMP/locked"
grep -q "(lock): another ezlift montecarlo process" "$TMP/err" && ok || bad "lock message: $(cat "$TMP/err")"
run lock-same-protocol 2 flock -n "$TMP/locked/lock" "$EZ" montecarlo --zones 4 "${SMALL[@]}" --out "$TMP/locked"
{ [ -e "$TMP/locked/protocol.json" ] || [ -e "$TMP/locked/trials.jsonl" ]; } && bad "a refused run wrote into the directory" || ok
# DIR/lock a symbolic link (to another file: it was truncated and got the pid) or a FIFO: refused.
mkdir -p "$TMP/symlock"
printf 'precious\n' >"$TMP/victim.txt"
ln -s "$TMP/victim.txt" "$TMP/symlock/lock"
run lock-symlink 2 "$EZ" montecarlo --zones 4 "${SMALL[@]}" --out "$TMP/symlock"
[ "$(cat "$TMP/victim.txt")" = precious ] && ok || bad "lock-symlink: the link's target was changed"
mkdir -p "$TMP/fifolock" && mkfifo "$TMP/fifolock/lock"
run lock-fifo 2 "$EZ" montecarlo --zones 4 "${SMALL[@]}" --out "$TMP/fifolock"
run lock-symlink-merge 2 "$EZ" montecarlo merge --out "$TMP/symlock" "$TMP/locked"
[ "$(cat "$TMP/victim.txt")" = precious ] && ok || bad "lock-symlink-merge: the link's target was changed"
# Two runs started at the same moment (the reported race: --zones 4 against 8, --seed 1 against
# 2): one finishes (0), the other is refused (2), and the directory resumes with the winner's command.
race() {  # race NAME ARGS_A... -- ARGS_B...
  local name="$1" d="$TMP/race_$1"
  shift
  local -a A=() B=()
  while [ "$1" != "--" ]; do A+=("$1"); shift; done
  shift
  B=("$@")
  "$EZ" montecarlo "${A[@]}" "${SMALL[@]}" --out "$d" --quiet 2>"$TMP/race_a" &
  local pa=$!
  "$EZ" montecarlo "${B[@]}" "${SMALL[@]}" --out "$d" --quiet 2>"$TMP/race_b" &
  local pb=$!
  wait $pa; local ca=$?
  wait $pb; local cb=$?
  local -a W=()
  if [ $ca -eq 0 ] && [ $cb -eq 2 ]; then W=("${A[@]}"); elif [ $ca -eq 2 ] && [ $cb -eq 0 ]; then W=("${B[@]}"); else
    bad "race-$name: exit codes $ca and $cb (expected 0 and 2): $(cat "$TMP/race_a" "$TMP/race_b")"; return
  fi
  ok
  # The resume checks every record against the winner's protocol (no summary: its plots cost seconds).
  run "race-$name-resume" 0 "$EZ" montecarlo "${W[@]}" "${SMALL[@]}" --out "$d"
  grep -q "(0 now, 2 from earlier runs" "$TMP/err" && ok || bad "race-$name: the winner's study is incomplete: $(cat "$TMP/err")"
}
race zones --zones 4 -- --zones 8
race seeds --zones 4 --seed 1 -- --zones 4 --seed 2

# ---- issue 21 (12): each failing call reports its own errno ----
chmod 755 "$TMP"
NOBODY=()
if [ "$(id -u)" -eq 0 ]; then NOBODY=(setpriv --reuid=65534 --regid=65534 --clear-groups); fi
if [ "$(id -u)" -ne 0 ] || command -v setpriv >/dev/null; then
  mkdir -p "$TMP/ro" && chmod 555 "$TMP/ro"
  run readonly-out 2 "${NOBODY[@]}" "$EZ" montecarlo --zones 4 "${SMALL[@]}" --out "$TMP/ro/study"
  grep -q "ro/study: (directory): cannot create: Permission denied" "$TMP/err" && ok || bad "readonly-out: $(cat "$TMP/err")"
  cp -r "$TMP/a" "$TMP/unreadable" && chmod 000 "$TMP/unreadable/trials.jsonl"
  run unreadable-trials 2 "${NOBODY[@]}" "$EZ" montecarlo summary "$TMP/unreadable"
  grep -q "unreadable/trials.jsonl: (file): cannot open for reading: Permission denied" "$TMP/err" && ok ||
    bad "unreadable-trials (was: silently no trials): $(cat "$TMP/err")"
else
  echo "SKIP readonly-out, unreadable-trials: root without setpriv"
fi

# The Slurm script checks the study's arguments before submitting anything.
SLURM_SCRIPT="$(dirname "$0")/../../tools/slurm_montecarlo.sh"
run slurm-bad-planner 2 bash "$SLURM_SCRIPT" --shards 2 --out "$TMP/sl" --ezlift "$EZ" -- --zones 4 --budgets 1 --planners warp
[ -e "$TMP/sl" ] && bad "slurm script created its directory on bad input" || ok
run slurm-bad-shards 2 bash "$SLURM_SCRIPT" --shards 0 --out "$TMP/sl" --ezlift "$EZ" -- --zones 4 --budgets 1
run slurm-dry-run-ok 0 "$EZ" montecarlo "${PROTO[@]}" --out "$TMP/dry" --shard 1/3 --dry-run
[ -e "$TMP/dry" ] && bad "--dry-run wrote its directory" || ok
for sub in "" merge summary; do run "help-$sub" 0 "$EZ" montecarlo $sub --help; done

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
