#!/usr/bin/python3
"""Plots the validation data written by the tests (build/validation/) into docs/img/.

Run after `ctest -L validation` (and `-L long` for the Re = 1000 cavity):
    /usr/bin/python3 scripts/plot_validation.py
"""
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
val = os.path.join(root, "build", "validation")
out = os.path.join(root, "docs", "img")
os.makedirs(out, exist_ok=True)


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def cavity():
    files = sorted(glob.glob(os.path.join(val, "cavity", "*_centrelines.csv")))
    if not files:
        return
    fig, ax = plt.subplots(1, 2, figsize=(10, 4.5))
    for path in files:
        name = os.path.basename(path).replace("_centrelines.csv", "")
        r = rows(path)
        y = [float(x["y"]) for x in r]
        x = [float(q["x"]) for q in r]
        ax[0].plot([float(q["u"]) for q in r], y, "-", label=f"{name}")
        ax[0].plot([float(q["u_ghia"]) for q in r], y, "o", mfc="none", color=ax[0].lines[-1].get_color())
        ax[1].plot(x, [float(q["v"]) for q in r], "-", label=f"{name}")
        ax[1].plot(x, [float(q["v_ghia"]) for q in r], "o", mfc="none", color=ax[1].lines[-1].get_color())
    ax[0].set_xlabel("u / U on x = 0.5")
    ax[0].set_ylabel("y / L")
    ax[1].set_xlabel("x / L")
    ax[1].set_ylabel("v / U on y = 0.5")
    ax[0].legend(fontsize=8)
    fig.suptitle("Lid-driven cavity: lines HFDIB-VDB, circles Ghia et al. 1982")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "cavity_centrelines.png"), dpi=110)


def convergence():
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    p = os.path.join(val, "poiseuille", "convergence.csv")
    if os.path.exists(p):
        r = rows(p)
        h = [1.0 / float(q["cells_across"]) for q in r]
        ax.loglog(h, [float(q["max_error_over_umax"]) for q in r], "o-", label="Poiseuille (max error / u_max)")
    for path in sorted(glob.glob(os.path.join(val, "taylor_green", "convergence_*.csv"))):
        scheme = os.path.basename(path)[len("convergence_"):-4]
        r = rows(path)
        h = [2 * 3.141592653589793 / float(q["n"]) for q in r]
        ax.loglog(h, [float(q["max_error_over_U"]) for q in r], "s-", label=f"Taylor-Green, {scheme} (dt ~ h)")
    hs = [0.02, 0.4]
    ax.loglog(hs, [0.5 * x * x for x in hs], "k--", label="slope 2")
    ax.set_xlabel("h")
    ax.set_ylabel("max velocity error (relative)")
    ax.legend(fontsize=8)
    ax.set_title("Observed order of accuracy")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "convergence.png"), dpi=110)


cavity()
convergence()
print("plots written to", out, file=sys.stderr)
