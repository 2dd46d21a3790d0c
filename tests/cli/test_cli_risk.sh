#!/usr/bin/env bash
# Risk features of the command line (ctest "cli_risk"): the risk block of path files, plan
# --range-scale and --max-risk (P <= EPS on several scenarios), verify's report, the `ezlift risk`
# sweep (files, figure, resume after SIGKILL, a second sweep on the same directory refused) and
# bad input (exit 2, one line).
# Usage: test_cli_risk.sh EZLIFT_BINARY [--no-figure]
set -uo pipefail
EZ="$1"
FIG="${2:-}"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL $*"; fail=$((fail + 1)); }
py() { /usr/bin/python3 - "$@"; }

# bad NAME CMD...: exit 2 with one "ezlift: " line.
expect_bad() {
  local name="$1"; shift
  timeout -k 5 60 "$@" >"$TMP/out" 2>"$TMP/err" </dev/null
  local got=$?
  if [ "$got" -ne 2 ]; then bad "$name: exit $got, expected 2"; sed 's/^/  | /' "$TMP/err" | head -3; return; fi
  if [ "$(wc -l <"$TMP/err")" -ne 1 ] || ! grep -q '^ezlift: ' "$TMP/err"; then
    bad "$name: not one 'ezlift: ' line"; sed 's/^/  | /' "$TMP/err" | head -3; return
  fi
  ok
}

# Scenarios with uncertain ranges: the default one and two generated ones, sigma 0.1 on every zone.
"$EZ" generate --zones 8 --seed 4 -o "$TMP/g8.json" --quiet || bad "generate 8"
"$EZ" generate --zones 16 --seed 9 -o "$TMP/g16.json" --quiet || bad "generate 16"
py "$TMP" <<'PY'
import json, subprocess, sys
tmp = sys.argv[1]
for name in ("g8", "g16"):
    s = json.load(open(f"{tmp}/{name}.json"))
    for z in s["zones"]:
        z["range_sigma"] = 0.1
    json.dump(s, open(f"{tmp}/{name}s.json", "w"))
s = json.load(open(f"{tmp}/g8.json"))
s["zones"][0]["range_sigma"] = -0.1
json.dump(s, open(f"{tmp}/neg_sigma.json", "w"))
PY

# Every solved path file carries its risk block; verify reports the margin.
"$EZ" plan --time 0.2 -o "$TMP/p.json" --quiet || bad "plan default"
py "$TMP/p.json" <<'PY' && ok || bad "risk block of a plain plan"
import json, sys
p = json.load(open(sys.argv[1]))
r = p["risk"]
assert r["margin"] >= 1.0, r
assert len(r["zone_margins"]) == 16 and min(m for m in r["zone_margins"] if m is not None) == r["margin"]
assert "engagement_probability" not in r
PY
"$EZ" verify --path "$TMP/p.json" 2>"$TMP/err" && grep -q "margin" "$TMP/err" && ok || bad "verify reports the margin"

# --range-scale: margin >= S, recorded.
"$EZ" plan --time 0.3 --range-scale 1.25 -o "$TMP/p125.json" --quiet || bad "plan --range-scale 1.25"
py "$TMP/p125.json" <<'PY' && ok || bad "range-scale record"
import json, sys
p = json.load(open(sys.argv[1]))
assert p["range_scale"] == 1.25 and p["risk"]["margin"] >= 1.25, (p.get("range_scale"), p["risk"]["margin"])
PY

# --max-risk: the reported P <= EPS on several scenarios and bounds.
for sc in g8s g16s; do
  for eps in 0.05 0.01 0.3; do
    "$EZ" plan --scenario "$TMP/$sc.json" --planner connect-rrtstar --time 0.3 --max-risk "$eps" -o "$TMP/r.json" --quiet
    code=$?
    if [ "$code" -eq 3 ]; then continue; fi  # no path within the budget is an honest answer
    [ "$code" -eq 0 ] || { bad "plan --max-risk $eps on $sc: exit $code"; continue; }
    py "$TMP/r.json" "$eps" <<'PY' && ok || bad "max-risk $eps on $sc: P above the bound"
import json, sys
p = json.load(open(sys.argv[1]))
assert p["max_risk"] == float(sys.argv[2])
assert p["risk"]["engagement_probability"] <= float(sys.argv[2]), p["risk"]
PY
  done
done

# The sweep: files, figure, monotone report present, margins >= scales (>= 1 levels).
"$EZ" risk --scales 0.9,1,1.2 --time 0.2 --jobs 2 --out "$TMP/sweep" $FIG --quiet || bad "risk sweep"
for f in pareto.json pareto.csv scenario.json sweep.json levels.jsonl; do [ -s "$TMP/sweep/$f" ] && ok || bad "sweep: no $f"; done
if [ -z "$FIG" ]; then [ -s "$TMP/sweep/risk_front.png" ] && [ -s "$TMP/sweep/risk_front.svg" ] && ok || bad "sweep: no figure"; fi
py "$TMP/sweep" <<'PY' && ok || bad "sweep results"
import json, os, sys
d = sys.argv[1]
j = json.load(open(os.path.join(d, "pareto.json")))
assert j["kind"] == "scales" and [l["level"] for l in j["levels"]] == [0.9, 1, 1.2]
for l in j["levels"]:
    if l["solved"]:
        assert l["margin"] >= l["level"] * (1 - 1e-4), l
        p = json.load(open(os.path.join(d, l["path_file"])))
        assert abs(p["length"] - l["length"]) < 1e-12
assert isinstance(j["non_monotone"], list) and j["pareto_front"]
assert len(open(os.path.join(d, "pareto.csv")).read().splitlines()) == 4
PY
"$EZ" risk --max-risks 0.2,0.02 --scenario "$TMP/g8s.json" --time 0.2 --out "$TMP/sweep_p" --no-figure --quiet
case $? in 0|3) ok ;; *) bad "risk --max-risks" ;; esac
py "$TMP/sweep_p" <<'PY' && ok || bad "max-risk sweep: P above a bound"
import json, os, sys
j = json.load(open(os.path.join(sys.argv[1], "pareto.json")))
for l in j["levels"]:
    if l["solved"]:
        assert l["engagement_probability"] <= l["level"], l
PY

# Resume after SIGKILL: the rerun keeps finished levels and completes the rest, one record each.
setsid "$EZ" risk --scales 1,1.05,1.1,1.15,1.2,1.25 --time 0.3 --out "$TMP/kill" --no-figure --quiet &
pid=$!
for _ in $(seq 1 100); do [ -s "$TMP/kill/levels.jsonl" ] && break; sleep 0.1; done
kill -KILL -- -"$pid" 2>/dev/null; wait "$pid" 2>/dev/null
before=$(wc -l <"$TMP/kill/levels.jsonl" 2>/dev/null || echo 0)
"$EZ" risk --scales 1,1.05,1.1,1.15,1.2,1.25 --time 0.3 --out "$TMP/kill" --no-figure 2>"$TMP/err"
[ $? -eq 0 ] && ok || bad "resumed sweep failed"
py "$TMP/kill" "$before" <<'PY' && ok || bad "resumed sweep records"
import json, os, sys
d = sys.argv[1]
lines = [json.loads(l) for l in open(os.path.join(d, "levels.jsonl"))]
idx = sorted(l["index"] for l in lines)
assert idx == list(range(6)), idx
assert int(sys.argv[2]) >= 1
PY
grep -q "resumed" "$TMP/err" && ok || bad "resumed sweep does not say it resumed"
# Another protocol on the same directory, and a second sweep while one runs: refused.
expect_bad "risk: other levels in the same directory" "$EZ" risk --scales 1,2 --time 0.3 --out "$TMP/kill" --no-figure
"$EZ" risk --scales 1,1.1,1.2,1.3 --time 0.5 --out "$TMP/busy" --no-figure --quiet &
bpid=$!
for _ in $(seq 1 100); do [ -e "$TMP/busy/lock" ] && break; sleep 0.05; done
sleep 0.2
expect_bad "risk: a second sweep on a busy directory" "$EZ" risk --scales 1,1.1,1.2,1.3 --time 0.5 --out "$TMP/busy" --no-figure
wait "$bpid"

# Bad input: one line, exit 2.
expect_bad "plan --range-scale 0" "$EZ" plan --range-scale 0
expect_bad "plan --range-scale -1" "$EZ" plan --range-scale -1
expect_bad "plan --range-scale inf" "$EZ" plan --range-scale inf
expect_bad "plan --range-scale nan" "$EZ" plan --range-scale nan
expect_bad "plan --max-risk 0" "$EZ" plan --scenario "$TMP/g8s.json" --max-risk 0
expect_bad "plan --max-risk 1" "$EZ" plan --scenario "$TMP/g8s.json" --max-risk 1
expect_bad "plan --max-risk 1.5" "$EZ" plan --scenario "$TMP/g8s.json" --max-risk 1.5
expect_bad "plan --max-risk without sigma" "$EZ" plan --max-risk 0.05
expect_bad "plan --max-risk with --range-scale" "$EZ" plan --scenario "$TMP/g8s.json" --max-risk 0.05 --range-scale 1.1
expect_bad "negative range_sigma" "$EZ" plan --scenario "$TMP/neg_sigma.json"
grep -q "range_sigma" "$TMP/err" && ok || bad "negative range_sigma: error does not name the field"
expect_bad "risk: no levels" "$EZ" risk --out "$TMP/x1"
expect_bad "risk: both kinds" "$EZ" risk --scales 1 --max-risks 0.1 --out "$TMP/x2"
expect_bad "risk: scale 0" "$EZ" risk --scales 0,1 --out "$TMP/x3"
expect_bad "risk: scale nan" "$EZ" risk --scales 1,nan --out "$TMP/x4"
expect_bad "risk: duplicate level" "$EZ" risk --scales 1,1 --out "$TMP/x5"
expect_bad "risk: max-risk 1" "$EZ" risk --scenario "$TMP/g8s.json" --max-risks 0.1,1 --out "$TMP/x6"
expect_bad "risk: max-risks without sigma" "$EZ" risk --max-risks 0.1 --out "$TMP/x7"
expect_bad "risk: runs 0" "$EZ" risk --scales 1 --runs 0 --out "$TMP/x8"
expect_bad "risk: jobs 0" "$EZ" risk --scales 1 --jobs 0 --out "$TMP/x9"
touch "$TMP/afile"
expect_bad "risk: --out is a file" "$EZ" risk --scales 1 --out "$TMP/afile"
for x in x1 x2 x3 x4 x5 x6 x7 x8 x9; do [ -e "$TMP/$x" ] && bad "risk bad input left $x behind" || ok; done

echo "cli_risk: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
