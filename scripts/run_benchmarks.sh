#!/usr/bin/env bash
# Runs the fluid-step benchmark matrix (one process per row, so peak memory is per case) and
# prints the Markdown table quoted in docs/BENCHMARKS.md. Usage: scripts/run_benchmarks.sh [STEPS]
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-10}
bin=build/benchmarks/bench_fluid_step
echo "| case | box | fluid cells | fluid / allocated | threads | s/step (median) | ns/cell/step | p-iter/step | visc-iter/step | adv/visc/p % | peak MiB | solver B/cell | setup s |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for n in 64 128 192; do
  for t in 1 2; do "$bin" cavity "$n" "$t" "$steps"; done
done
for n in 128; do
  for t in 1 2; do "$bin" sphere "$n" "$t" "$steps"; done
done
