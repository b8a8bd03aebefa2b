#!/usr/bin/env bash
# Installs brvean's build dependencies (Debian 12 packages) if missing, then
# configures and builds in build/. Used by the README quick start and by CI.
set -euo pipefail
cd "$(dirname "$0")/.."
PACKAGES="build-essential cmake ninja-build ccache pkg-config libeigen3-dev libceres-dev
  libsuitesparse-dev libfftw3-dev libyaml-cpp-dev libcli11-dev libgtest-dev libspectra-dev
  python3-matplotlib python3-dev python3-pybind11 python3-numpy python3-pytest python3-yaml
  python3-venv python3-pip python3-setuptools python3-pandas
  libopenmpi-dev openmpi-bin"
missing=""
for p in $PACKAGES; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
if [ -n "$missing" ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "installing:$missing"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing
fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null
cmake --build build -j "$(nproc)"
