#!/usr/bin/env bash
# Installs every Debian 12 package the project needs (DESIGN.md section 8) and builds the
# pipeline's executables into build/ (target `pipeline`; the README's test command builds the
# tests and benchmarks). Idempotent: when everything is installed and built it only checks.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(
  build-essential cmake ninja-build git pkg-config
  libeigen3-dev libsuitesparse-dev libyaml-cpp-dev libhdf5-dev libcgal-dev
  libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev clang-format
  python3 python3-numpy python3-matplotlib python3-h5py paraview python3-paraview
  openfoam libopm-simulators-bin libopm-common-dev libopm-common-bin dpkg-dev
  slurm-wlm munge
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#PACKAGES[@]} Debian packages present"
fi

BUILD_DIR="${BUILD_DIR:-build}"
flow/openfoam/fetch_headers.sh
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)" --target pipeline
echo "setup: built the pipeline into $BUILD_DIR/ (fracsim: $BUILD_DIR/fracsim/fracsim); the test command builds the tests"
