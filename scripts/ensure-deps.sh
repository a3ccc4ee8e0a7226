#!/usr/bin/env bash
# Installs the Debian 12 packages mcswarm needs to build, test, benchmark and plot, and to view and
# test the browser viewer (node and npm, Debian's Chromium), if any are missing. Safe to run any
# number of times: it does nothing when everything is present. The viewer's npm packages come
# from scripts/ensure-viewer-deps.sh.
# `scripts/ensure-deps.sh sanitize` also installs clang 14's sanitizer and libFuzzer runtimes, for the
# `sanitize` preset (make test-sanitize, make fuzz).
set -euo pipefail

packages=(
  g++ clang cmake ninja-build make pkg-config
  libfmt-dev libcli11-dev libtomlplusplus-dev libsqlite3-dev nlohmann-json3-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin
  python3 python3-matplotlib python3-numpy python3-scipy python3-mpmath
  chromium
  python3-dev pybind11-dev python3-pybind11 python3-pandas python3-pytest
  python3-pip python3-setuptools python3-wheel
)
# node and npm: Debian's nodejs and npm packages, unless a node (with npm) is installed already.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then packages+=(nodejs npm); fi
if [[ "${1:-}" == "sanitize" ]]; then
  packages+=(libclang-rt-14-dev)
fi

missing=()
for package in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$package" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$package")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

echo "mcswarm: installing missing Debian packages: ${missing[*]}"
sudo=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "mcswarm: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
