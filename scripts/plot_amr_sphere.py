#!/usr/bin/python3
"""Speed against accuracy of the adaptive grid (issue 8): the fixed sphere at Re 20.

Reads the CSV of benchmarks/amr_sphere.cc (bench_amr_sphere) and draws the drag error against
wall time and against cell count, for the uniform grids and the adaptive ones, into a PNG.
The reference is the finest uniform grid of the file (the same scheme; the uniform sequence is
not in its asymptotic range, so no extrapolation is attempted).

usage: plot_amr_sphere.py RUNS.csv OUT.png
"""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(path, out):
    rows = list(csv.DictReader(open(path)))
    for r in rows:
        r["cpd"] = int(r["cells_per_diameter"])
        r["levels"] = int(r["levels"])
        r["cd"] = float(r["cd"])
        r["seconds"] = float(r["setup_s"]) + float(r["step_s"])
        r["cells"] = int(r["cells"])
    uniform = {r["cpd"]: r for r in rows if r["levels"] == 1}
    adaptive = [r for r in rows if r["levels"] > 1]
    ref = uniform[max(uniform)]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
    # Left: error against the finest uniform grid, against wall time.
    ax = axes[0]
    us = [uniform[k] for k in sorted(uniform) if uniform[k] is not ref]
    ax.plot([r["seconds"] for r in us], [100 * abs(r["cd"] / ref["cd"] - 1) for r in us], "o-",
            label="uniform")
    ax.plot([r["seconds"] for r in adaptive],
            [100 * abs(r["cd"] / ref["cd"] - 1) for r in adaptive], "s", label="adaptive")
    for r in us + adaptive:
        tag = (f"{r['cpd']}/D" if r["levels"] == 1
               else f"{r['cpd']}/D, {r['levels']} lev, band {float(r['band_cells']):.0f}")
        ax.annotate(tag, (r["seconds"], 100 * abs(r["cd"] / ref["cd"] - 1)), fontsize=7,
                    xytext=(3, 3), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time, 2 threads (s)")
    ax.set_ylabel(f"|C_D / C_D(uniform {ref['cpd']}/D) - 1| (%)")
    ax.set_title(f"against the finest uniform grid ({ref['seconds']:.0f} s)", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    # Right: each adaptive grid against the uniform grid of its own finest spacing.
    ax = axes[1]
    for r in adaptive:
        u = uniform.get(r["cpd"])
        if not u:
            continue
        x, y = u["seconds"] / r["seconds"], 100 * (r["cd"] / u["cd"] - 1)
        ax.plot(x, y, "s", color="C1")
        ax.annotate(f"{r['cpd']}/D, {r['levels']} lev, band {float(r['band_cells']):.0f}, "
                    f"{u['cells'] / r['cells']:.0f}x fewer cells", (x, y), fontsize=7,
                    xytext=(3, 3), textcoords="offset points")
    ax.axhspan(-1, 1, color="C2", alpha=0.12, label="within 1 % (issue 8)")
    ax.axhline(0, color="grey", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("speed-up over the uniform grid of the same finest spacing")
    ax.set_ylabel("C_D / C_D(uniform, same spacing) - 1 (%)")
    ax.set_title("the adaptive grid's own error", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.suptitle("Fixed sphere at Re 20 on uniform and adaptive grids (bench_amr_sphere)")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}: reference C_D {ref['cd']:.4f} (uniform {ref['cpd']}/D)")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
