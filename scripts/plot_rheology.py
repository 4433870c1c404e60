#!/usr/bin/python3
"""Relative viscosity against volume fraction from rheometer sweeps (scripts/rheology_sweep.py).

Reads one or more results.csv, plots the measured eta_r (wall shear stress, filled markers, 95 %
error bars) and the stresslet estimate (hollow markers), one colour per shape and aspect ratio,
against Einstein, Batchelor (6.2 phi^2), the Krieger-Dougherty band for spheres (phi_m 0.58-0.64,
shaded) and, for each aspect ratio present, Maron-Pierce with phi_m(r_p) of Mueller et al. (2011)
in the colour of its points. Runs that failed or have no eta_r are left out; runs not steady over
the averaging window are drawn faded. The y axis is logarithmic when the measured values span more
than a factor 3.

usage: /usr/bin/python3 scripts/plot_rheology.py RESULTS.csv [RESULTS.csv ...] -o PNG [--title T]
"""
import argparse
import csv
import os
import sys

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rheology_models as rm  # noqa: E402

MARKERS = {"sphere": "o", "rod": "^", "cylinder": "^", "fibre": "^", "fiber": "^", "prolate": "^",
           "platelet": "s", "disc": "s", "disk": "s", "glitter": "s", "oblate": "s"}
OTHER_MARKERS = "DvP*Xph<>"


def number(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return None
    return v if np.isfinite(v) else None


def finite(values, cap=1e6):
    """The model curve with its divergence (inf at phi >= phi_m) capped, for drawing."""
    return np.minimum(np.asarray(values, dtype=float), cap)


def truthy(text):
    return str(text).strip().lower() in ("true", "1", "yes")


def read_points(paths):
    """{(shape, r_p, variant): [point dict]} of the usable rows of every results.csv."""
    groups, skipped = {}, 0
    for path in paths:
        with open(path, newline="") as f:
            for r in csv.DictReader(f):
                phi, eta = number(r.get("volume_fraction")), number(r.get("eta_r"))
                status = (r.get("status") or "ok").strip()
                if phi is None or eta is None or status not in ("ok", "skipped"):
                    skipped += 1
                    continue
                r_p = number(r.get("aspect_ratio"))
                r_p = 1.0 if r_p is None else float(f"{r_p:.3g}")
                shape = (r.get("shape") or "?").strip()
                variant = (r.get("variant") or "").strip()  # e.g. "lubrication"; optional column
                groups.setdefault((shape, r_p, variant), []).append({
                    "phi": phi, "eta": eta, "ci": number(r.get("eta_r_ci95")) or 0.0,
                    "eta_s": number(r.get("eta_r_stresslet")),
                    "ci_s": number(r.get("eta_r_stresslet_ci95")) or 0.0,
                    "steady": truthy(r.get("eta_r_steady", "true"))})
    return groups, skipped


def group_label(shape, r_p, variant=""):
    base = shape if shape == "sphere" and r_p == 1 else f"{shape}, r_p = {r_p:g}"
    return f"{base}, {variant}" if variant else base


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("results", nargs="+", help="results.csv of rheology_sweep.py")
    p.add_argument("-o", "--output", required=True, help="PNG to write")
    p.add_argument("--title", default="Relative viscosity of the suspension")
    args = p.parse_args()

    groups, skipped = read_points(args.results)
    if not groups:
        sys.exit(f"no usable runs in {', '.join(args.results)}")
    keys = sorted(groups, key=lambda k: (k[0] != "sphere", k[0], k[1], k[2]))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fallback = iter(OTHER_MARKERS * 4)
    marker_of = {}
    for shape, _, _ in keys:
        if shape not in marker_of:
            marker_of[shape] = MARKERS.get(shape.lower()) or next(fallback)

    measured = [q["eta"] for k in keys for q in groups[k]]
    measured += [q["eta_s"] for k in keys for q in groups[k] if q["eta_s"] is not None]
    tops = [q["eta"] + q["ci"] for k in keys for q in groups[k]]
    tops += [q["eta_s"] + q["ci_s"] for k in keys for q in groups[k] if q["eta_s"] is not None]
    phi_max = max(q["phi"] for k in keys for q in groups[k])
    x_max = min(0.62, max(0.1, 1.15 * phi_max))
    log_y = max(measured) / max(min(measured), 1e-12) > 3

    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    x = np.linspace(0.0, x_max, 400)
    ax.plot(x, rm.einstein(x), "k:", lw=1.2, label="Einstein, 1 + 2.5 phi")
    ax.plot(x, rm.batchelor(x), "k--", lw=1.2, label="Batchelor, + 6.2 phi$^2$")
    lo, hi = rm.PHI_M_SPHERES
    kd_hi, kd_lo = finite(rm.krieger_dougherty(x, lo)), finite(rm.krieger_dougherty(x, hi))
    ax.fill_between(x, kd_lo, kd_hi, color="0.6", alpha=0.35, lw=0,
                    label=f"Krieger-Dougherty, phi_m {lo:g}-{hi:g}")

    handles_extra, curves_drawn = [], set()
    for i, key in enumerate(keys):
        shape, r_p, variant = key
        c, m = colours[i % len(colours)], marker_of[shape]
        pts = sorted(groups[key], key=lambda q: q["phi"])
        if r_p not in curves_drawn:  # one curve per aspect ratio, in its first group's colour
            curves_drawn.add(r_p)
            phi_m = rm.mueller_phi_m(r_p)
            ax.plot(x, finite(rm.maron_pierce(x, phi_m)), "-", color=c, lw=1.0, alpha=0.8,
                    label=f"Maron-Pierce, Mueller phi_m({r_p:g}) = {phi_m:.3f}")
        for steady in (True, False):
            sel = [q for q in pts if q["steady"] == steady]
            if not sel:
                continue
            alpha = 1.0 if steady else 0.35
            ax.errorbar([q["phi"] for q in sel], [q["eta"] for q in sel],
                        yerr=[q["ci"] for q in sel], fmt=m, color=c, ms=7, capsize=3,
                        alpha=alpha, zorder=3,
                        label=group_label(shape, r_p, variant)
                        if steady or len(sel) == len(pts) else None)
            sel_s = [q for q in sel if q["eta_s"] is not None]
            if sel_s:
                ax.errorbar([q["phi"] for q in sel_s], [q["eta_s"] for q in sel_s],
                            yerr=[q["ci_s"] for q in sel_s], fmt=m, color=c, mfc="none", ms=9,
                            capsize=2, elinewidth=0.8, alpha=alpha, zorder=3)
    handles_extra.append(Line2D([], [], ls="none", marker="o", color="0.3", ms=7,
                                label="filled: wall stress"))
    handles_extra.append(Line2D([], [], ls="none", marker="o", color="0.3", mfc="none", ms=9,
                                label="hollow: particle stresslet"))
    if any(not q["steady"] for k in keys for q in groups[k]):
        handles_extra.append(Line2D([], [], ls="none", marker="o", color="0.3", alpha=0.35, ms=7,
                                    label="faded: not steady"))

    y_top = max(max(tops) * (1.5 if log_y else 1.15), float(rm.batchelor(x_max)) * 1.05)
    y_bottom = min(0.95, min(measured) * 0.95)
    if log_y:
        ax.set_yscale("log")
    ax.set_ylim(y_bottom, y_top)
    ax.set_xlim(0, x_max)
    ax.set_xlabel("volume fraction phi")
    ax.set_ylabel("relative viscosity eta_r")
    ax.set_title(args.title)
    ax.grid(True, which="both", alpha=0.25)
    handles, _ = ax.get_legend_handles_labels()
    ax.legend(handles=handles + handles_extra, fontsize=7.5, loc="upper left", ncol=2)
    fig.tight_layout()
    folder = os.path.dirname(os.path.abspath(args.output))
    os.makedirs(folder, exist_ok=True)
    fig.savefig(args.output, dpi=120)
    n = sum(len(v) for v in groups.values())
    print(f"wrote {args.output}: {n} runs in {len(groups)} group(s)"
          f"{f', {skipped} left out (failed or no eta_r)' if skipped else ''}"
          f"{', log y' if log_y else ''}")


if __name__ == "__main__":
    main()
