#!/usr/bin/env bash
# End-to-end tests of `ezlift view` and `ezlift plan --view` without a browser (the browser tests
# are tests/viewer/test_viewer_browser.sh): pages written, their data, exit codes, one-line
# errors, nothing half-written, a missing three.js or viewer. Runs in the sanitizer builds too.
# Usage: test_cli_view.sh EZLIFT_BINARY TEST_DATA_DIR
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
  pass=$((pass + 1))
}
expect_in_err() {
  if grep -qF -- "$2" "$TMP/err"; then pass=$((pass + 1)); else
    echo "FAIL $1: stderr lacks '$2'"; sed 's/^/  | /' "$TMP/err" | head -5; fail=$((fail + 1)); fi
}
expect_absent() {  # expect_absent NAME PATH
  if [ -e "$2" ]; then echo "FAIL $1: $2 exists"; fail=$((fail + 1)); else pass=$((pass + 1)); fi
}
expect_count() {  # expect_count NAME FILE REGEX N: N matches of REGEX in FILE
  local got; got=$(grep -oE -- "$3" "$2" | wc -l)
  if [ "$got" -eq "$4" ]; then pass=$((pass + 1)); else echo "FAIL $1: $got matches of '$3', expected $4"; fail=$((fail + 1)); fi
}

check view-help 0 "$EZ" view --help
check view-version 0 "$EZ" view --version

# A page: the zones (meshes, range tables), the path, three.js and the viewer inlined.
check view 0 "$EZ" view --scenario "$S" --path "$P" --output "$TMP/v.html"
expect_in_err view "6 zones, 1 path"
expect_count view-zones "$TMP/v.html" '"name":"ez_[0-9]+"' 6
expect_count view-path "$TMP/v.html" '"closest_zone":' 1
expect_count view-three "$TMP/v.html" '"three":"data:text/javascript;base64,' 1
expect_count view-status "$TMP/v.html" 'id="ezlift-status"' 1
expect_count view-slots "$TMP/v.html" '@(TITLE|DATA|IMPORTMAP|VIEWER|GENERATOR)@' 0
# The default scenario, no path, and the page size at the default mesh error (issue: <= 5 MB).
check view-default 0 "$EZ" view -q --output "$TMP/d.html"
expect_count view-default-zones "$TMP/d.html" '"name":"ez_[0-9]+"' 16
size=$(stat -c %s "$TMP/d.html")
[ "$size" -le 5000000 ] && pass=$((pass + 1)) || { echo "FAIL view-default: $size bytes"; fail=$((fail + 1)); }
# Several paths with the same file name get distinct legend names; the title is escaped.
mkdir -p "$TMP/a" "$TMP/b"
cp "$P" "$TMP/a/p.json"
cp "$P" "$TMP/b/p.json"
check view-two 0 "$EZ" view -q --scenario "$S" --path "$TMP/a/p.json" --path "$TMP/b/p.json" --title '<b>R&D</b>' --output "$TMP/two.html"
expect_count view-two-names "$TMP/two.html" '"name":"p( \(2\))?","planner"' 2
expect_count view-title "$TMP/two.html" '<title>&lt;b&gt;R&amp;D&lt;/b&gt;</title>' 1
# A device is written in place.
check view-dev-null 0 "$EZ" view -q --scenario "$S" --path "$P" --output /dev/null

# Bad input: exit 2, one line, no page written, an existing page kept.
echo old >"$TMP/keep.html"
check view-mismatched-start 2 "$EZ" view --scenario "$DATA/example_free_goal_heading.json" --path "$P" --output "$TMP/keep.html"
expect_in_err view-mismatched-start "start"
expect_in_err view-mismatched-start "planned for another scenario"
check view-mismatched-domain 2 "$EZ" view --scenario "$DATA/example_rectangular_domain.json" --path "$P" --output "$TMP/keep.html"
grep -qx old "$TMP/keep.html" && pass=$((pass + 1)) || { echo "FAIL view-mismatched: page overwritten"; fail=$((fail + 1)); }
# Same endpoints, other zones: shown, with the verifier's verdict on the page.
check view-verified 0 "$EZ" view -q --scenario "$S" --path "$P" --output "$TMP/ok.html"
expect_count view-verified "$TMP/ok.html" '"verified":true' 1
check view-missing-path 2 "$EZ" view --scenario "$S" --path "$TMP/nope.json" --output "$TMP/bad.html"
expect_in_err view-missing-path "nope.json"
echo '{"status": "solved"' >"$TMP/trunc.json"
check view-truncated-path 2 "$EZ" view --scenario "$S" --path "$TMP/trunc.json" --output "$TMP/bad.html"
check view-path-is-dir 2 "$EZ" view --scenario "$S" --path "$TMP" --output "$TMP/bad.html"
"$EZ" plan -q --scenario "$S" --iterations 1 --output "$TMP/nosol.json"
check view-no-solution 2 "$EZ" view --scenario "$S" --path "$TMP/nosol.json" --output "$TMP/bad.html"
expect_in_err view-no-solution "no path"
check view-missing-scenario 2 "$EZ" view --scenario "$TMP/none.json" --output "$TMP/bad.html"
check view-bad-scenario 2 "$EZ" view --scenario "$DATA/bad/r_max_zero.json" --output "$TMP/bad.html"
check view-no-output 2 "$EZ" view --scenario "$S"
check view-output-ext 2 "$EZ" view --scenario "$S" --output "$TMP/bad.png"
expect_in_err view-output-ext ".html"
check view-output-no-dir 2 "$EZ" view --scenario "$S" --output "$TMP/nodir/bad.html"
touch "$TMP/afile"
check view-output-under-file 2 "$EZ" view --scenario "$S" --output "$TMP/afile/bad.html"
# A directory nobody may create files in, even root (the tests may run as root).
check view-output-unwritable 2 "$EZ" view --scenario "$S" --output /sys/ezlift-view-test.html
mkdir -p "$TMP/dir.html"
check view-output-is-dir 2 "$EZ" view --scenario "$S" --output "$TMP/dir.html"
for e in 0 -1 nan inf "" 1e-9; do
  check "view-mesh-max-error-'$e'" 2 "$EZ" view --scenario "$S" --mesh-max-error "$e" --output "$TMP/bad.html"
done
"$EZ" generate --zones 5000 --output "$TMP/many.json" 2>/dev/null
check view-too-many-triangles 2 "$EZ" view --scenario "$TMP/many.json" --output "$TMP/bad.html"
expect_in_err view-too-many-triangles "raise --mesh-max-error"
expect_absent view-bad "$TMP/bad.html"
expect_absent view-bad-png "$TMP/bad.png"

# Missing three.js or viewer: exit 6, one line saying what to do, no page.
check view-no-three 6 env EZLIFT_THREE_DIR="$TMP/nothree" "$EZ" view --scenario "$S" --output "$TMP/bad.html"
expect_in_err view-no-three "tools/setup.sh"
check view-no-viewer 6 env EZLIFT_VIEWER_DIR="$TMP/noviewer" "$EZ" view --scenario "$S" --output "$TMP/bad.html"
expect_absent view-missing-dependency "$TMP/bad.html"

# plan --view: the page of the plan just made; a bad page name fails before planning.
check plan-view 0 "$EZ" plan -q --scenario "$S" --iterations 1500 --seed 2 --output "$TMP/pv.json" --view "$TMP/pv.html"
expect_count plan-view-path "$TMP/pv.html" '"closest_zone":' 1
expect_count plan-view-margin "$TMP/pv.html" '"margin":[1-9][0-9.e+-]*,' 1  # the certified path margin, >= 1
expect_count plan-view-name "$TMP/pv.html" '"name":"pv","planner":"connect-rrtstar"' 1
check plan-view-ext 2 "$EZ" plan --scenario "$S" --iterations 1500 --view "$TMP/pv.svg"
expect_in_err plan-view-ext "--view"
check plan-view-no-dir 2 "$EZ" plan --scenario "$S" --iterations 1500 --view "$TMP/nodir/pv.html"
# A scenario too big for a page fails before planning: no path file either.
check plan-view-too-many-triangles 2 "$EZ" plan --scenario "$TMP/many.json" --iterations 10 --output "$TMP/many-path.json" --view "$TMP/many.html"
expect_in_err plan-view-too-many-triangles "raise --mesh-max-error"
expect_absent plan-view-too-many-triangles "$TMP/many-path.json"
"$EZ" plan -q --scenario "$S" --iterations 1 --view "$TMP/ns.html"
[ $? -eq 3 ] && pass=$((pass + 1)) || { echo "FAIL plan-view-no-solution: exit code"; fail=$((fail + 1)); }
expect_count plan-view-no-solution "$TMP/ns.html" '"closest_zone":' 0
expect_count plan-view-no-solution-zones "$TMP/ns.html" '"name":"ez_[0-9]+"' 6

echo "view CLI tests: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
