#!/usr/bin/env bash
# Configures the clang build with AddressSanitizer + UndefinedBehaviorSanitizer and the libFuzzer
# targets in DIR (default build-asan), shared by scripts/sanitize.sh and scripts/fuzz.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build-asan}
CC=clang CXX=clang++ cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHFDIB_BUILD_FUZZERS=ON -DHFDIB_BUILD_BENCHMARKS=OFF > /dev/null
