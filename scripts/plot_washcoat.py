#!/usr/bin/python3
"""Charts of a washcoat run folder (docs/WASHCOAT.md): deposit_profile.png (deposit volume
fraction and pore filling against depth below the wall's inlet face) and deposit_time.png
(injected, deposited, in-wall and out-through-the-outlet volume over time).
Usage: plot_washcoat.py RUNDIR  (needs Debian's python3-matplotlib)"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

run = sys.argv[1]
profile = list(csv.DictReader(open(f"{run}/profile.csv")))
depth = [0.5e6 * (float(p["depth_lo_m"]) + float(p["depth_hi_m"])) for p in profile]
fig, ax = plt.subplots(figsize=(5, 4))
ax.barh(depth, [float(p["deposit_fraction"]) for p in profile],
        height=[1e6 * (float(p["depth_hi_m"]) - float(p["depth_lo_m"])) for p in profile],
        color="tab:red", alpha=0.7, label="deposit volume fraction")
ax.plot([float(p["pore_filling"]) for p in profile], depth, "k.-", label="pore filling")
ax.axhline(0, color="grey", lw=0.8)
ax.invert_yaxis()
ax.set_xlabel("fraction")
ax.set_ylabel("depth below the wall's inlet face (um; < 0: on the wall)")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(f"{run}/deposit_profile.png", dpi=120)

rows = list(csv.DictReader(open(f"{run}/washcoat_series.csv")))
t = [1e3 * float(r["time"]) for r in rows]
unit = 1e-27 * 1e18  # volume units -> um^3
fig, ax = plt.subplots(figsize=(5, 4))
for key, label in [("injected", "injected"), ("deposited", "deposited"),
                   ("in_wall", "deposited in the wall"), ("left", "out through the outlet")]:
    ax.plot(t, [unit * float(r[key + "_volume_units"]) for r in rows], label=label)
ax.set_xlabel("time (ms)")
ax.set_ylabel("particle volume (um^3)")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(f"{run}/deposit_time.png", dpi=120)
print(f"{run}/deposit_profile.png, {run}/deposit_time.png")
