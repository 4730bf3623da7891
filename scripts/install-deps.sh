#!/usr/bin/env bash
# Installs, with apt-get, whatever lvstab needs to build, test and benchmark that is
# not already on this Debian machine. Idempotent: runs `apt-get update` only when a
# package is missing, and does nothing at all when everything is present.
set -euo pipefail

packages=(
  build-essential make cmake ninja-build pkg-config git
  libeigen3-dev libspectra-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-format clang-tidy ccache
  pybind11-dev python3-dev python3-numpy python3-pytest python3-jsonschema python3-yaml
  libtbb-dev libboost-math-dev libopenmpi-dev openmpi-bin
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The report's plotting library, the browser and its driver (scripts/install-report-deps.sh).
bash "$(dirname "$0")/install-report-deps.sh"
