#!/usr/bin/env bash
# Builds HFDIB-VDB and runs the CI test tiers (unit, app, validation; not long).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
rm -f build/validation/summary.csv
ctest --test-dir build --output-on-failure -j "$(nproc)" -LE long
