#!/usr/bin/python3
"""Settling-sphere charts from the runs of tests/solvers/coupling/test_settling_sphere.cc.

Reads build/validation/settling/runs.csv (one line per run) and <case>_<N>cpd.csv (trajectories),
writes docs/settling_<case>.png: settling speed against time for every resolution with the measured
terminal velocity of ten Cate et al. (2002), and the terminal-velocity error against cells per
diameter and against CPU time.

usage: /usr/bin/python3 scripts/plot_settling.py [BUILD_DIR] [CASE]   (defaults: build E4)
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    case = sys.argv[2] if len(sys.argv) > 2 else "E4"
    folder = os.path.join(build, "validation", "settling")
    with open(os.path.join(folder, "runs.csv")) as f:
        runs = [r for r in csv.DictReader(f) if r["case"] == case]
    if not runs:
        sys.exit(f"no runs of {case} in {folder}/runs.csv")
    # The latest run of each resolution.
    latest = {}
    for r in runs:
        latest[float(r["cells_per_diameter"])] = r
    cpds = sorted(latest)
    u_ref = float(runs[0]["u_ref_m_s"])

    fig, (ax_t, ax_n, ax_c) = plt.subplots(1, 3, figsize=(14, 4.2))
    for n in cpds:
        path = os.path.join(folder, f"{case}_{int(n)}cpd.csv")
        if not os.path.exists(path):
            continue
        with open(path) as f:
            rows = list(csv.DictReader(f))
        ax_t.plot([float(r["t_s"]) for r in rows], [float(r["w_m_s"]) for r in rows],
                  label=f"{int(n)} cells/D")
    ax_t.axhline(u_ref, color="k", ls="--", label="ten Cate et al. 2002, u_inf")
    ax_t.set_ylim(0, 1.1 * u_ref)
    ax_t.set_xlabel("t (s)")
    ax_t.set_ylabel("settling speed (m/s)")
    ax_t.set_title(f"ten Cate {case}: settling speed")
    ax_t.legend(fontsize=8)

    err = [abs(float(latest[n]["rel_error"])) * 100 for n in cpds]
    cpu = [float(latest[n]["cpu_s"]) for n in cpds]
    ax_n.loglog(cpds, err, "o-", label="measured")
    ax_n.loglog(cpds, [err[0] * cpds[0] / n for n in cpds], "k:", label="first order")
    ax_n.axhline(3, color="r", ls="--", label="3 % (issue 5)")
    ax_n.set_xlabel("cells per diameter")
    ax_n.set_ylabel("|u_max / u_inf - 1| (%)")
    ax_n.set_title("error against resolution")
    ax_n.legend(fontsize=8)

    ax_c.loglog(cpu, err, "o-")
    for n, c, e in zip(cpds, cpu, err):
        ax_c.annotate(f"{int(n)}", (c, e), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax_c.axhline(3, color="r", ls="--")
    ax_c.set_xlabel("CPU time (s, both threads)")
    ax_c.set_ylabel("|error| (%)")
    ax_c.set_title("error against cost")
    for ax in (ax_n, ax_c):
        ax.yaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_yticks([2, 3, 4, 6, 8, 10])
    ax_n.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax_n.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax_n.set_xticks(cpds)
    fig.tight_layout()
    out = os.path.join("docs", f"settling_{case}.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
