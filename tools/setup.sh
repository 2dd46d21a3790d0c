#!/usr/bin/env bash
# Installs every dependency of ezlift from Debian packages. Idempotent and quiet when all is
# present; needs root (or sudo) only when something is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config
  ninja-build lld  # faster builds: tools/build.sh and tools/run_tests.sh use Ninja, CMake links with lld
  libfcl-dev libccd-dev libompl-dev libeigen3-dev libassimp-dev
  nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  python3 python3-matplotlib python3-numpy
  python3-dev pybind11-dev python3-pytest  # the Python package ezlift (python/) and its tests
  ompl-demos slurm-wlm munge
  doxygen
  chromium  # the viewer's browser tests (tests/viewer/test_viewer_browser.sh)
  clang libclang-rt-14-dev  # sanitizer builds and libFuzzer (tools/run_tests.sh)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# npm fetches three.js below; any npm will do (Debian's package, or one bundled with nodejs).
command -v npm >/dev/null 2>&1 || missing+=(npm)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "ezlift setup: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq >/dev/null
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# three.js for `ezlift view` (inlined into every page it writes): the npm package `three`, pinned
# to one version and checked against the registry's integrity hash, unpacked into
# third_party/three/ (not in git; the build and the installed ezlift find it there).
three_version=0.169.0
three_integrity=sha512-Ed906MA3dR4TS5riErd4QBsRGPcx+HBDX2O5yYE5GqJeFQTPU+M56Va/f/Oph9X7uZo3W3o4l2ZhBZ6f6qUv0w==
three_dir=third_party/three
if [ "$(cat "$three_dir/VERSION" 2>/dev/null)" != "$three_version" ]; then
  echo "ezlift setup: fetching three@$three_version (npm pack) into $three_dir" >&2
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  (cd "$tmp" && npm pack --silent "three@$three_version" >/dev/null)
  tarball="$tmp/three-$three_version.tgz"
  got="sha512-$(python3 -c 'import base64, hashlib, sys; print(base64.b64encode(hashlib.sha512(open(sys.argv[1], "rb").read()).digest()).decode())' "$tarball")"
  if [ "$got" != "$three_integrity" ]; then
    echo "ezlift setup: three@$three_version: integrity mismatch (got $got)" >&2
    exit 1
  fi
  tar -xzf "$tarball" -C "$tmp" package/build/three.module.min.js \
      package/examples/jsm/controls/OrbitControls.js package/LICENSE
  mkdir -p "$tmp/three" third_party
  cp "$tmp/package/build/three.module.min.js" "$tmp/package/examples/jsm/controls/OrbitControls.js" \
     "$tmp/package/LICENSE" "$tmp/three/"
  echo "$three_version" > "$tmp/three/VERSION"
  rm -rf "$three_dir"
  mv "$tmp/three" "$three_dir"
fi
