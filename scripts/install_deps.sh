#!/usr/bin/env bash
# Installs HFDIB-VDB's build dependencies from Debian 12 packages. Idempotent.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
PKGS=(
  build-essential cmake ninja-build pkg-config
  libopenvdb-dev libboost-iostreams-dev libtbb-dev libblosc-dev zlib1g-dev libimath-dev
  libeigen3-dev libsuitesparse-dev libcgal-dev libgmp-dev libmpfr-dev libhdf5-dev
  libcli11-dev libtomlplusplus-dev libspdlog-dev libfmt-dev nlohmann-json3-dev libtiff-dev libpng-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenvdb-tools  # vdb_render, for the app test app_scene_vdb_render
  python3 python3-numpy  # numpy: tests/scripts (rheology models)
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
echo "dependencies: all installed"
