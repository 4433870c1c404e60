#!/usr/bin/env bash
# Builds HFDIB-VDB and runs the default scene (lid-driven cavity, Re = 100) into ./out/cavity.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
./build/apps/hfdib/hfdib run assets/cases/fluid/cavity_re100.toml -o out/cavity "$@"
