#!/usr/bin/env bash
# Resident memory over long runs (docs/BENCHMARKS.md, "Memory over long runs"): samples VmRSS of
# `hfdib run` every second and prints it at 10 %, 50 % and the end of the run, and its peak.
#   scripts/memory_flat.sh [DEM_STEPS] [COUPLED_STEPS]   (default 100000 and 10000)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/apps/hfdib/hfdib
dem=${1:-100000} coupled=${2:-10000}
out=$(mktemp -d)
sample() {  # name, then the command
  local name=$1
  shift
  "$@" > "$out/$name.log" 2>&1 &
  local pid=$! t=0
  : > "$out/$name.rss"
  while kill -0 $pid 2> /dev/null; do
    awk -v t=$t '/VmRSS/ {print t, $2}' /proc/$pid/status >> "$out/$name.rss" 2> /dev/null || true
    sleep 1
    t=$((t + 1))
  done
  wait $pid
  /usr/bin/python3 - "$out/$name.rss" "$name" <<'PY'
import sys
rows = [tuple(map(int, l.split())) for l in open(sys.argv[1]) if l.strip()]
kb = [r[1] for r in rows]
at = lambda f: kb[min(len(kb) - 1, int(f * (len(kb) - 1)))]
print(f"| {sys.argv[2]} | {len(kb)} s | {at(0.1) / 1024:.1f} | {at(0.5) / 1024:.1f} | "
      f"{kb[-1] / 1024:.1f} | {max(kb) / 1024:.1f} | {100 * (kb[-1] - at(0.1)) / at(0.1):+.1f} % |")
PY
}
echo "| run | wall | RSS at 10 % (MiB) | at 50 % | at the end | peak | end vs 10 % |"
echo "|---|---|---|---|---|---|---|"
sample "DEM, 200 spheres poured, $dem steps" $bin run assets/cases/dem/pour_spheres.toml \
  -o $out/dem --log quiet --set time.max_steps=$dem --set time.end=1e6 \
  --set output.fields_interval=0 --set output.series_every=1000
sample "coupled, a sphere settling in a 16^3 box, $coupled steps" $bin run \
  tests/app/cases/coupled_tiny.toml -o $out/coupled --log quiet --set time.max_steps=$coupled \
  --set time.end=1e6 --set output.series_every=100
rm -rf "$out"
