#!/usr/bin/python3
"""Speed against accuracy with a moving body (issues 5 and 8): the settling sphere, ten Cate E4.

Reads the CSV of benchmarks/amr_settling.cc (bench_amr_settling: composite grids, uniform and
adaptive, the fine band following the sphere) and docs/settling_runs.csv (the uniform MAC
solver of issue 5), and draws the error of the terminal velocity against the measured
u_inf = 0.128 m/s (ten Cate et al. 2002) against CPU time (left) and against cells (right).

With TRAJECTORIES.csv (columns case, cells_per_diameter, levels, band_cells, t_s, z_m, w_m_s) and
OUT2.png it also draws the settling speed against time of each case with its measured u_inf.
That file is the bench's per-run trajectory files (t_s, z_m, w_m_s, leaves) with the run's case,
cells/D, levels and band put in front; docs/amr_settling_trajectories.csv keeps every
(steps / 150)-th row of the runs it plots.

usage: plot_amr_settling.py AMR_RUNS.csv MAC_RUNS.csv OUT.png [TRAJECTORIES.csv OUT2.png]
"""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(amr_path, mac_path, out):
    amr = [r for r in csv.DictReader(open(amr_path)) if r["case"] == "E4"]
    latest = {}  # the latest MAC run of each resolution
    for r in csv.DictReader(open(mac_path)):
        if r["case"] == "E4":
            latest[r["cells_per_diameter"]] = r
    mac = list(latest.values())
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
    series = [
        ("uniform MAC solver (issue 5)",
         [(float(r["cpu_s"]), float(r["rel_error"]), 0.1 * 0.1 * 0.16 / (0.015 / float(r["cells_per_diameter"])) ** 3,
           f"{r['cells_per_diameter']}/D") for r in mac], "o-"),
        ("uniform composite",
         [(float(r["cpu_s"]), float(r["rel_error"]), float(r["mean_leaves"]),
           f"{r['cells_per_diameter']}/D") for r in amr if r["levels"] == "1"], "^-"),
        ("adaptive composite",
         [(float(r["cpu_s"]), float(r["rel_error"]), float(r["mean_leaves"]),
           f"{r['cells_per_diameter']}/D, {r['levels']} lev, band {r['band_cells']}+{r['buffer_cells']}")
          for r in amr if r["levels"] != "1"], "s"),
    ]
    for ax, col, xlabel in ((axes[0], 0, "CPU time, all threads (s)"),
                            (axes[1], 2, "cells (mean leaves over the run)")):
        for label, pts, style in series:
            pts = sorted(pts)
            ax.plot([p[col] for p in pts], [100 * abs(p[1]) for p in pts], style, label=label)
            for p in pts:
                ax.annotate(p[3], (p[col], 100 * abs(p[1])), fontsize=6.5, xytext=(3, 3),
                            textcoords="offset points")
        ax.axhline(3, color="grey", lw=0.8, ls="--")
        ax.set_xscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("|u_max / 0.128 m/s - 1| (%)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Settling sphere, ten Cate et al. 2002 E4 (Re 32): error against cost; "
                 "dashed: the issue's 3 %", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


U_INF = {"E1": 0.038, "E2": 0.060, "E3": 0.091, "E4": 0.128}  # tencate2002_settling.csv


def trajectories(path, out):
    rows = list(csv.DictReader(open(path)))
    cases = sorted({r["case"] for r in rows})
    fig, axes = plt.subplots(1, len(cases), figsize=(3.6 * len(cases), 3.6), squeeze=False)
    for ax, case in zip(axes[0], cases):
        runs = {}
        for r in rows:
            if r["case"] == case:
                key = (f"{r['cells_per_diameter']}/D, {r['levels']} lev" +
                       (f", band {r['band_cells']}" if r["levels"] != "1" else ""))
                runs.setdefault(key, []).append((float(r["t_s"]), float(r["w_m_s"])))
        for key, pts in runs.items():
            ax.plot([p[0] for p in pts], [p[1] for p in pts], label=key)
        ax.axhline(U_INF[case], color="k", ls="--", lw=0.8, label="ten Cate u_inf")
        ax.set_title(f"{case}", fontsize=10)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("settling speed (m/s)")
        ax.set_ylim(0, 1.1 * U_INF[case])
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(*sys.argv[1:4])
    if len(sys.argv) > 5:
        trajectories(sys.argv[4], sys.argv[5])
