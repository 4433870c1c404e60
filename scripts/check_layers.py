#!/usr/bin/python3
"""Checks every project #include against the layer rules (docs/METHOD.md, "Layers"):

  engine              knows no physics: includes only engine/
  geometry            knows no fluid and no dynamics: engine/, geometry/
  solvers/fluid       knows no particles: engine/, geometry/, solvers/fluid/
  solvers/dem         runs without a fluid: engine/, geometry/, solvers/dem/
  solvers/coupling    the fluid and the DEM: the above and solvers/coupling/
  solvers/amr         the adaptive grid (and its bodies): the above and solvers/amr/
  solvers/rheology    the rheometer's physics: the above and solvers/rheology/
  solvers/washcoat    the slurry's sizes and accounting: engine/, solvers/washcoat/
  run                 the run layer: every solver, never apps/
  apps, tests, benchmarks: anything

No solver includes the run layer (a driver). Prints each target's includes by layer and every
violation; exits 1 if there is one. Usage: check_layers.py [ROOT]
"""
import os
import re
import sys
from collections import Counter, defaultdict

ROOT = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

BELOW = {
    "engine": {"engine"},
    "geometry": {"engine", "geometry"},
    "solvers/fluid": {"engine", "geometry", "solvers/fluid"},
    "solvers/dem": {"engine", "geometry", "solvers/dem"},
    "solvers/coupling": {"engine", "geometry", "solvers/fluid", "solvers/dem", "solvers/coupling"},
    "solvers/amr": {"engine", "geometry", "solvers/fluid", "solvers/dem", "solvers/coupling",
                    "solvers/amr"},
    "solvers/rheology": {"engine", "geometry", "solvers/fluid", "solvers/dem",
                         "solvers/coupling", "solvers/rheology"},
    "solvers/washcoat": {"engine", "solvers/washcoat"},
    "run": {"engine", "geometry", "solvers/fluid", "solvers/dem", "solvers/coupling",
            "solvers/amr", "solvers/rheology", "solvers/washcoat", "run"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def layer_of(path):
    """The layer of a project path ("solvers/dem/X.h" -> "solvers/dem"), or None."""
    parts = path.split("/")
    if parts[0] == "solvers" and len(parts) > 2:
        return "solvers/" + parts[1]
    if parts[0] in ("engine", "geometry", "run", "apps", "tests", "benchmarks"):
        return parts[0]
    if parts[0] == "solvers":  # a file at the top of solvers/ (none should be there)
        return "solvers"
    return None


def main():
    violations = []
    uses = defaultdict(Counter)
    for top in ("engine", "geometry", "solvers", "run"):
        for dirpath, _, files in os.walk(os.path.join(ROOT, top)):
            for name in files:
                if not name.endswith((".h", ".cc")):
                    continue
                full = os.path.join(dirpath, name)
                rel = os.path.relpath(full, ROOT)
                layer = layer_of(rel)
                with open(full, encoding="utf-8", errors="replace") as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        target = layer_of(m.group(1))
                        if target is None:
                            continue  # generated or third-party header
                        uses[layer][target] += 1
                        if target not in BELOW.get(layer, set()):
                            violations.append(f"{rel}:{number}: {layer} includes {m.group(1)}")
    for layer in sorted(uses):
        counts = ", ".join(f"{t} {n}" for t, n in sorted(uses[layer].items()))
        print(f"{layer:18s} includes: {counts}")
    for v in violations:
        print("VIOLATION", v)
    print(f"{len(violations)} include-rule violation(s)")
    return 1 if violations else 0


if __name__ == "__main__":
    sys.exit(main())
