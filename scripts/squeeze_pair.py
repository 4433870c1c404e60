#!/usr/bin/python3
"""Two spheres squeezed together (assets/cases/coupled/squeeze_pair.toml) against the exact
resistance of two equal spheres approaching along their line of centres.

By symmetry the mid-plane between the spheres is a plane of zero normal velocity and zero shear
stress, so each sphere moves as a sphere approaching a free surface at distance h (half the gap):
Brenner (1961, Chem. Eng. Sci. 16:242; Maude 1961)
    lambda = 4/3 sinh(al) sum_n n(n+1)/((2n-1)(2n+3)) *
             [ (4 cosh^2((n+1/2) al) + (2n+1)^2 sinh^2(al)) / (2 sinh((2n+1) al) - (2n+1) sinh(2 al)) - 1 ],
    cosh(al) = (a + h) / a;   lambda -> a / (4 h) as h -> 0, 1 + 3 a / (4 (a + h)) far apart.
Prints, at gaps h/a, the measured lambda = |F_z| / (6 pi mu a v) of each sphere and, for the
cut-offs asked, that plus the sub-grid squeeze force of solvers/dem/Lubrication.h
(6 pi mu R*^2 v_rel (1/delta - 1/delta_c), R* = a/2, delta = 2 h), which prescribed bodies do
not receive in the run.

usage: /usr/bin/python3 scripts/squeeze_pair.py DIR [--cutoffs 0.75,1.0] [--cell 1.25e-4]
       [--radius 5e-4] [--mu 1.0] [--speed 0.01]
"""
import argparse
import math
import os
import sys

import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from squeeze_brenner import brenner_free  # noqa: E402


def main(argv):
    p = argparse.ArgumentParser()
    p.add_argument("dir")
    p.add_argument("--cutoffs", default="0.75,1.0", help="sub-grid cut-offs, fluid cells")
    p.add_argument("--cell", type=float, default=1.25e-4)
    p.add_argument("--radius", type=float, default=5e-4)
    p.add_argument("--mu", type=float, default=1.0)
    p.add_argument("--speed", type=float, default=0.01, help="each sphere's speed, m/s")
    p.add_argument("--gaps", default="0.5,0.3,0.15,0.1,0.05,0.03,0.02")
    args = p.parse_args(argv)
    a, v = args.radius, args.speed
    d = np.genfromtxt(args.dir + "/bodies.csv", delimiter=",", names=True)
    bodies = [d[d["id"] == i] for i in (0, 1)]
    h = (bodies[1]["z"] - bodies[0]["z"] - 2 * a) / 2
    stokes = 6 * math.pi * args.mu * a * v
    cuts = [float(c) for c in args.cutoffs.split(",")]
    print("| h/a | gap (cells) | exact | resolved (each sphere) | " +
          " | ".join(f"+ sub-grid, h_c = {c:g} cells" for c in cuts) + " |")
    print("|---" * (4 + len(cuts)) + "|")
    for g in (float(x) for x in args.gaps.split(",")):
        rows = np.where(h > 0)[0]
        i = rows[np.argmin(np.abs(h[rows] / a - g))]
        exact = brenner_free(h[i] / a)
        lam = [abs(b["hydro_fz"][i]) / stokes for b in bodies]
        totals = []
        for c in cuts:
            dc, gap = c * args.cell, max(2 * h[i], 0.005 * a / 2)
            sub = (a / 2) * (1 / gap - 1 / dc) if gap < dc else 0.0
            totals.append(f"{(lam[1] + sub) / exact:.3f}")
        print(f"| {h[i] / a:.3f} | {2 * h[i] / args.cell:.2f} | {exact:.3f} | "
              f"{lam[0] / exact:.3f} / {lam[1] / exact:.3f} | " + " | ".join(totals) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
