#!/usr/bin/env bash
# Installs every dependency of ezlift from Debian packages. Idempotent and quiet when all is
# present; needs root (or sudo) only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libfcl-dev libccd-dev libompl-dev libeigen3-dev libassimp-dev
  nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  python3 python3-matplotlib python3-numpy
  ompl-demos slurm-wlm munge
  doxygen
  clang libclang-rt-14-dev  # sanitizer builds and libFuzzer (tools/run_tests.sh)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "ezlift setup: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq >/dev/null
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
