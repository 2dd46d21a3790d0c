#!/usr/bin/env bash
# The viewer page in a real browser: headless Chromium (Debian's `chromium`, installed by
# tools/setup.sh) loads pages written by `ezlift view` from disk (file://, no network, no
# server), runs their scripts and WebGL (SwiftShader), and
#   - the page's own status element #ezlift-status (read from the DOM, --dump-dom) says
#     "ok: 16 zones, 1 path" (and "2 paths", and another scenario's for the other pages);
#   - a page whose three.js is broken reports "error: ..." there (the status is live);
#   - the page's self-test (#selftest=1): hovering a zone in each view shows its model, and the
#     play loop advances the time;
#   - a screenshot of each view (lifted 3D, plan view at t, heading slice) is not blank and has
#     the zones' red and the path's blue (and the highlighted zone's orange in the plan view);
#   - the browser logs no console message (the page logs nothing when all is well; only
#     SwiftShader's performance notes about the browser's own read-back are ignored).
# A missing chromium is a failure, not a skip. Usage: test_viewer_browser.sh EZLIFT_BINARY DATA_DIR
set -uo pipefail
EZ="$1"
DATA="$2"
HERE="$(cd "$(dirname "$0")" && pwd)"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
PY=python3
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3  # Debian's, with Pillow (faster); any python3 works
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL $*"; fail=$((fail + 1)); }

CHROMIUM=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$CHROMIUM" ]; then
  echo "FAIL: chromium is not installed (run tools/setup.sh: it installs Debian's chromium)"
  exit 1
fi

# chromium [EXTRA_ARGS...] URL: stdout and stderr into $TMP/dom, $TMP/log
browse() {
  local url="${*: -1}"
  timeout 90 "$CHROMIUM" --headless --no-sandbox --disable-gpu --use-gl=swiftshader --enable-unsafe-swiftshader \
    --no-first-run --no-default-browser-check --disable-extensions --user-data-dir="$TMP/profile" \
    --enable-logging=stderr --v=0 --virtual-time-budget=5000 "${@:1:$#-1}" "$url" >"$TMP/dom" 2>"$TMP/log"
}
status_of() {  # the text of #ezlift-status in $TMP/dom
  sed -n 's/.*<span id="ezlift-status"[^>]*>\([^<]*\)<\/span>.*/\1/p' "$TMP/dom" | head -1
}
# browse, again (at most 3 runs) while the dumped DOM still holds the page's initial status: on a
# loaded machine headless Chromium can dump the DOM before the page's module script has run,
# although the screenshot of the same run shows the rendered scene (seen once in CI). A page whose
# script never runs keeps that status in every run and still fails; a script that throws sets
# "error: <message>", which is never retried.
browse_ran() {
  local attempt
  for attempt in 1 2 3; do
    browse "$@"
    [ "$(status_of)" != "error: the viewer script did not run" ] && return
  done
}
no_console() {  # NAME: no console message in the browser's log
  # SwiftShader's "GL Driver Message (OpenGL, Performance, ...): GPU stall due to ReadPixels" comes
  # from the headless browser reading the WebGL canvas back for its own compositing, not from the page.
  if grep 'CONSOLE' "$TMP/log" | grep -v 'GL Driver Message (OpenGL, Performance,' | grep -q .; then
    bad "$1: console messages:"; grep 'CONSOLE' "$TMP/log" | grep -v 'GL Driver Message (OpenGL, Performance,' | head -5 | sed 's/^/  | /'
  else ok; fi
}

# Two paths on the default scenario (fast, deterministic planners) and the pages.
"$EZ" plan -q --planner hybrid-astar --output "$TMP/hybrid.json" || bad "plan hybrid-astar"
"$EZ" plan -q --planner rrtconnect --seed 3 --iterations 20000 --output "$TMP/connect.json" || bad "plan rrtconnect"
"$EZ" view -q --path "$TMP/hybrid.json" --output "$TMP/one.html" || bad "view one path"
"$EZ" view -q --path "$TMP/hybrid.json" --path "$TMP/connect.json" --output "$TMP/two.html" || bad "view two paths"
# Another scenario: free goal heading (a vertical line in the lifted view), start heading π/4.
F="$DATA/example_free_goal_heading.json"
"$EZ" plan -q --scenario "$F" --planner hybrid-astar --output "$TMP/free.json" || bad "plan free goal heading"
"$EZ" view -q --scenario "$F" --path "$TMP/free.json" --output "$TMP/free.html" || bad "view free goal heading"

size=$(stat -c %s "$TMP/one.html")
[ "$size" -le 5000000 ] && ok || bad "page size $size bytes > 5 MB"
# Self-contained: no URL the browser would fetch (scripts, styles, images) outside data: URLs.
if grep -Eo '(src|href)="[^"]*"' "$TMP/one.html" | grep -v '"data:' | grep -q .; then bad "page references outside files"; else ok; fi

check_status() {  # NAME EXPECTED: the status in $TMP/dom
  local got; got=$(status_of)
  if [ "$got" = "$2" ]; then ok; else bad "$1: status '$got', expected '$2'"; grep -v '^$' "$TMP/log" | tail -5 | sed 's/^/  | /'; fi
}
expect_status() {  # NAME URL EXPECTED
  browse_ran --dump-dom "$2"
  check_status "$1" "$3"
  no_console "$1"
}
expect_status free-goal-heading "file://$TMP/free.html#selftest=1" "ok: 3 zones, 1 path (selftest passed)"
# Text from the command line and from files inside the page's script data: "<!--<script>"
# once switched the HTML parser into the script's double-escaped state (the script never ran).
"$EZ" view -q --scenario "$F" --path "$TMP/free.json" --title '<!--<script> x' --output "$TMP/inject.html" || bad "view with a hostile title"
expect_status hostile-title "file://$TMP/inject.html" "ok: 3 zones, 1 path"

# A page whose three.js throws: the status must say so (the "ok" above is not a constant).
mkdir -p "$TMP/broken-three"
echo "throw new Error('broken three for the test');" >"$TMP/broken-three/three.module.min.js"
echo "export class OrbitControls {}" >"$TMP/broken-three/OrbitControls.js"
EZLIFT_THREE_DIR="$TMP/broken-three" "$EZ" view -q --path "$TMP/hybrid.json" --output "$TMP/broken.html" || bad "view broken"
browse --dump-dom "file://$TMP/broken.html"
case "$(status_of)" in
  "error: "*"broken three for the test"*) ok ;;
  *) bad "broken page: status '$(status_of)', expected 'error: ...broken three for the test...'" ;;
esac

# One screenshot per view (of the two-path page; all three views of the one-path page), each
# checked for its colours, and the page's status in the same run.
shot() {  # NAME PAGE HASH STATUS COLOUR:MIN...
  local name="$1" page="$2" hash="$3" status="$4"; shift 4
  browse_ran --window-size=1000,750 --dump-dom --screenshot="$TMP/$name.png" "file://$TMP/$page#$hash"
  check_status "$name" "$status"
  if [ ! -s "$TMP/$name.png" ]; then bad "$name: no screenshot"; grep -v '^$' "$TMP/log" | tail -5; return; fi
  if $PY "$HERE/check_screenshot.py" "$TMP/$name.png" "$@"; then ok; else bad "$name: colours"; fi
  no_console "$name"
  [ -n "${EZLIFT_VIEWER_SCREENSHOTS:-}" ] && cp "$TMP/$name.png" "$EZLIFT_VIEWER_SCREENSHOTS/"
}
# The pages' self-test (#selftest=1, in ezlift_viewer.js) hovers zone 0 in each view shown and
# expects its tooltip, and steps the play loop; it says "(selftest passed)" or fails the status.
two="ok: 16 zones, 2 paths"
shot lifted two.html "view=lifted&psi=2.5" "$two" red:3000 blue:150 green:150 dark:200
shot plan two.html "view=plan&t=0.45" "$two" red:1500 orange:200 blue:150 green:150 dark:200
shot slice two.html "view=slice&psi=1.2&selftest=1" "$two (selftest passed)" red:1500 blue:150 green:150 dark:200
shot all one.html "view=all&t=0.45&psi=2.5&selftest=1" "ok: 16 zones, 1 path (selftest passed)" red:3000 orange:100 blue:300 dark:300

echo "viewer browser tests: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
