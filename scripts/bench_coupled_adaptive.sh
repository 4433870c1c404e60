#!/bin/bash
# Coupled runs of `hfdib run` on the uniform MAC grid and on the adaptive grid (3 levels), the
# settling sphere of ten Cate E4 (assets/cases/coupled/settling_sphere.toml, to t = 1 s) and the
# sphere pair (settling_pair_adaptive.toml, to 2.5 s): wall time, cells, steps, the largest
# settling speed before 1.5 D above the floor. Usage: scripts/bench_coupled_adaptive.sh BUILD OUT
# (docs/BENCHMARKS.md, "Session 18").
set -e
BIN=${1:-build}/apps/hfdib/hfdib
OUT=${2:-/tmp/bench_coupled_adaptive}
CASES=$(dirname "$0")/../assets/cases/coupled
mkdir -p "$OUT"
COMMON="--set output.fields_interval=0 --set output.progress_every=100000 --set output.checkpoint_minutes=0"
run() {  # name case extra...
  local name=$1 case=$2; shift 2
  "$BIN" run "$CASES/$case" -o "$OUT/$name" $COMMON "$@" > "$OUT/$name.log" 2>&1
  /usr/bin/python3 - "$OUT/$name" "$name" "$OUT/$name.log" <<'PY'
import csv, re, sys
d, name = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(d + "/bodies.csv")))
u = max((-float(r["vz"]) for r in rows if float(r["z"]) > 1.5 * 0.015), default=0)
log = open(sys.argv[3]).read()
steps, wall = re.search(r"done: (\d+) steps, t = [^,]+, wall ([0-9.]+) s", log).groups()
cells = re.search(r"(\d+) fluid cells in", log) or re.search(r"(\d+) leaves on average", log)
print(f"{name:28s} {cells.group(1):>8s} cells {int(steps):5d} steps {float(wall):8.1f} s "
      f"{1e3 * float(wall) / int(steps):7.1f} ms/step  u_max {u:.5f} m/s ({100 * (u / 0.128 - 1):+.2f} % of ten Cate)")
PY
}
run e4_6cpd_uniform settling_sphere.toml --set time.end=1.0
run e4_6cpd_adaptive settling_sphere.toml --set time.end=1.0 --set refinement.levels=3
run e4_6cpd_adaptive_dt settling_sphere.toml --set time.end=1.0 --set refinement.levels=3 --set time.dt_fixed=0.0078125 --set time.dt_max=0.01
run e4_12cpd_adaptive settling_sphere.toml --set time.end=1.0 --set refinement.levels=3 --set domain.cells=[80,80,128] --set refinement.band_cells=6 --set refinement.buffer_cells=3
run pair_6cpd_adaptive settling_pair_adaptive.toml
run pair_6cpd_uniform settling_pair_adaptive.toml --set refinement.levels=1
