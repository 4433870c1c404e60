#!/usr/bin/python3
"""Speed against accuracy of the rheometer: eta_r at one phi against resolution and CPU time.

Reads a CSV with one row per run (cells_per_diameter, volume_fraction, eta_r, eta_r_ci95,
eta_r_stresslet, wall_seconds, cpu_seconds) and draws two panels: the error against cells per
diameter and against CPU seconds, for the plates' and the stresslets' estimates. The error is
measured two ways: from the finest run (self-convergence), and as the distance to the
Krieger-Dougherty band (phi_m 0.58-0.64; 0 inside it).

usage: /usr/bin/python3 scripts/plot_rheology_resolution.py RUNS.csv -o PNG [--title T]
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rheology_models as rm  # noqa: E402


def band_distance(eta, phi):
    lo, hi = (float(rm.krieger_dougherty(phi, m)) for m in (0.64, 0.58))
    return 0.0 if lo <= eta <= hi else (eta - hi) / hi if eta > hi else (eta - lo) / lo


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("runs")
    p.add_argument("-o", "--output", required=True)
    p.add_argument("--title", default="Rheometer, spheres: error against resolution and cost")
    p.add_argument("--cpu-label", default="CPU seconds (user, 2 threads)",
                   help="x label of the cost panel")
    a = p.parse_args()
    lines = [line for line in open(a.runs) if not line.startswith("#")]
    rows = sorted(csv.DictReader(lines), key=lambda r: float(r["cells_per_diameter"]))
    cpd = [float(r["cells_per_diameter"]) for r in rows]
    cpu = [float(r["cpu_seconds"]) for r in rows]
    phi = float(rows[-1]["volume_fraction"])
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
    for key, label, m in (("eta_r", "plates", "o"), ("eta_r_stresslet", "stresslets", "s")):
        eta = [float(r[key]) for r in rows]
        finest = eta[-1]
        self_err = [100 * abs(e / finest - 1) for e in eta[:-1]]
        kd = [100 * abs(band_distance(e, float(r["volume_fraction"]))) for e, r in zip(eta, rows)]
        for ax, x in ((axes[0], cpd), (axes[1], cpu)):
            ax.plot(x[:-1], self_err, m + "-", label=f"{label}: |eta - eta(finest)|")
            ax.plot(x, kd, m + "--", mfc="none", label=f"{label}: distance to the KD band")
    for ax, xl in ((axes[0], "cells per diameter"), (axes[1], a.cpu_label)):
        ax.set_xlabel(xl)
        ax.set_ylabel("error, %")
        ax.grid(alpha=0.3)
    axes[1].set_xscale("log")
    for x, c in zip(cpu, cpd):
        axes[1].annotate(f"{c:.0f}", (x, 0), textcoords="offset points", xytext=(0, -14),
                         ha="center", fontsize=8)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"{a.title} (phi = {phi:.3f})")
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print(f"wrote {a.output}: {len(rows)} runs")


if __name__ == "__main__":
    main()
