#!/usr/bin/python3
"""The drag of a sphere settling onto a plane against Brenner's exact resistance.

Reads DIR/bodies.csv of assets/cases/coupled/squeeze_sphere.toml runs (one body) and prints, at
the gaps h/a asked for, the measured resistance factor
    lambda_m = F_net / (6 pi mu a |v_z|),   F_net = (rho_p - rho_f) V g
(quasi-steady: the sphere's relaxation time is ~1e-4 s, its approach over a gap a ~2e-2 s) next
to Brenner's (1961, Chem. Eng. Sci. 16:242) series for a sphere moving normal to a plane wall,
    lambda = 4/3 sinh(al) sum_n n(n+1)/((2n-1)(2n+3)) *
             [ (2 sinh((2n+1) al) + (2n+1) sinh(2 al)) / (4 sinh^2((n+1/2) al) - (2n+1)^2 sinh^2(al)) - 1 ],
    cosh(al) = (a + h) / a,
and their ratio. The ratio at h = a shows the resolved drag's own error and the box's (periodic
sides 4 D, lid); below one cell the sub-grid lubrication supplies the difference.

usage: /usr/bin/python3 scripts/squeeze_brenner.py DIR [DIR ...] [--radius 5e-4] [--mu 1.0]
       [--rho-p 2000] [--rho-f 1000] [--g 2000] [--csv OUT.csv]
"""
import argparse
import math
import sys

import numpy as np


def _series(h_over_a, bracket, terms):
    """4/3 sinh(al) sum_n n(n+1)/((2n-1)(2n+3)) (bracket(n, al) - 1), cosh(al) = 1 + h/a."""
    al = math.acosh(1 + h_over_a)
    s = 0.0
    for n in range(1, terms + 1):
        term = n * (n + 1) / ((2 * n - 1) * (2 * n + 3)) * (bracket(n, al) - 1)
        s += term
        if abs(term) < 1e-15 * abs(s):
            break
    return 4.0 / 3.0 * math.sinh(al) * s


def brenner(h_over_a, terms=400):
    """Sphere moving normal to a rigid plane (no-slip) at gap h."""
    return _series(h_over_a, lambda n, al: (
        (2 * math.sinh((2 * n + 1) * al) + (2 * n + 1) * math.sinh(2 * al)) /
        (4 * math.sinh((n + 0.5) * al) ** 2 - (2 * n + 1) ** 2 * math.sinh(al) ** 2)), terms)


def brenner_free(h_over_a, terms=400):
    """Sphere moving normal to a free surface at distance h: by symmetry, each of two equal
    spheres approaching each other with a gap 2 h (Maude 1961)."""
    return _series(h_over_a, lambda n, al: (
        (4 * math.cosh((n + 0.5) * al) ** 2 + (2 * n + 1) ** 2 * math.sinh(al) ** 2) /
        (2 * math.sinh((2 * n + 1) * al) - (2 * n + 1) * math.sinh(2 * al))), terms)


def main(argv):
    p = argparse.ArgumentParser()
    p.add_argument("dirs", nargs="+")
    p.add_argument("--radius", type=float, default=5e-4)
    p.add_argument("--mu", type=float, default=1.0, help="dynamic viscosity, Pa s")
    p.add_argument("--rho-p", type=float, default=2000)
    p.add_argument("--rho-f", type=float, default=1000)
    p.add_argument("--g", type=float, default=2000)
    p.add_argument("--gaps", default="1,0.5,0.25,0.15,0.1,0.05,0.03,0.02")
    p.add_argument("--csv")
    a = p.parse_args(argv)
    r = a.radius
    f_net = (a.rho_p - a.rho_f) * 4.0 / 3.0 * math.pi * r ** 3 * a.g
    gaps = [float(x) for x in a.gaps.split(",")]
    rows = []
    print("| run | " + " | ".join(f"h/a = {g:g}" for g in gaps) + " |")
    print("|---|" + "---|" * len(gaps))
    print("| Brenner lambda | " + " | ".join(f"{brenner(g):.3f}" for g in gaps) + " |")
    for d in a.dirs:
        b = np.genfromtxt(d + "/bodies.csv", delimiter=",", names=True)
        h = (b["z"] - r) / r
        vz = -b["vz"]
        end = int(np.argmin(h)) + 1  # the approach only (no rebound or jitter after the lock)
        h, vz = h[:end], vz[:end]
        order = np.argsort(h)  # h falls with time; interpolate in increasing h
        cells = []
        for g in gaps:
            if g < h.min() or g > h.max():
                cells.append("-")
                continue
            v = float(np.interp(g, h[order], vz[order]))
            lam = f_net / (6 * math.pi * a.mu * r * v)
            ratio = lam / brenner(g)
            rows.append((d, g, lam, brenner(g), ratio))
            cells.append(f"{lam:.3f} ({ratio:.3f})")
        print(f"| {d} | " + " | ".join(cells) + " |")
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("run,h_over_a,lambda_measured,lambda_brenner,ratio\n")
            for row in rows:
                f.write("{},{:g},{:.6g},{:.6g},{:.6g}\n".format(*row))


if __name__ == "__main__":
    main(sys.argv[1:])
