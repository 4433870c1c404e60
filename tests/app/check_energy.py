#!/usr/bin/env python3
"""check_energy.py OUTDIR TOLERANCE: a DEM run without a fluid or driven bodies must not gain
energy. From OUTDIR/series.csv: the total mechanical energy (kinetic + potential) of every row
stays below its initial value times (1 + TOLERANCE), and the bodies touched something."""
import csv
import sys

out, tolerance = sys.argv[1], float(sys.argv[2])
rows = list(csv.DictReader(open(f"{out}/series.csv")))
energy = [float(r["kinetic_energy"]) + float(r["potential_energy"]) for r in rows]
assert max(int(float(r["contacts"])) for r in rows) > 0, "nothing touched"
peak = max(range(len(energy)), key=lambda i: energy[i])
gain = energy[peak] / energy[0] - 1
print(f"initial energy {energy[0]:.6g} J, largest {energy[peak]:.6g} J at row {peak} "
      f"(gain {gain:+.3%}), final {energy[-1]:.6g} J ({energy[-1] / energy[0] - 1:+.3%})")
assert gain <= tolerance, f"energy grew by {gain:.3%} (allowed {tolerance:.3%})"
print("PASS")
