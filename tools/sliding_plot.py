#!/usr/bin/env python3
"""Figures of docs/reports/sliding-drops.md from a sweep's output folder (pfsph sweep, collect step).

usage: sliding_plot.py OUT ASSETS
  OUT/results.csv, fits.csv, regimes.csv, runs/ID/final.csv  ->  ASSETS/ca-bo.png, regimes.png, films.png
Run by /usr/bin/python3 (Debian's matplotlib).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def num(r, k):
    try:
        return float(r[k])
    except (KeyError, ValueError):
        return math.nan


def plate_of(r):
    """As sliding/report.cpp's Row::plate(): the surface and, with noise, the temperature."""
    surface = "prewetted" if num(r, "film") > 0 else "dry"
    kT = num(r, "kT")
    return f"{surface} T*={kT:.3g}" if kT > 0 else surface


PLATE_COLOURS = ["tab:blue", "tab:red", "tab:cyan", "tab:orange", "tab:green", "tab:purple"]


def main(out, assets):
    os.makedirs(assets, exist_ok=True)
    # drops only: a film check (a film alone on the plate) has no speed or shape
    res = [r for r in rows(os.path.join(out, "results.csv")) if r["status"] == "done" and r["excluded"] != "film check"]
    fits = rows(os.path.join(out, "fits.csv"))
    regimes = rows(os.path.join(out, "regimes.csv"))
    ratios = sorted({num(r, "ratio") for r in res})
    # T* = 0 first (dry blue, prewetted red, as before), then the noisy plates
    plates = sorted({plate_of(r) for r in res}, key=lambda p: (" T*=" in p, p.startswith("prewetted"), p))
    plate_colours = list(zip(plates, PLATE_COLOURS * 2))
    mus = sorted({num(r, "mu") for r in res})
    markers = "osD^v"

    # Ca against Bo sin(alpha), one panel per wettability
    n = max(1, len(ratios))
    cols = min(n, 2)
    rws = (n + cols - 1) // cols
    fig, axes = plt.subplots(rws, cols, figsize=(5.2 * cols, 3.9 * rws), squeeze=False)
    for k, ratio in enumerate(ratios):
        ax = axes[k // cols][k % cols]
        theta = next((num(r, "theta") for r in res if num(r, "ratio") == ratio), math.nan)
        for plate, colour in plate_colours:
            sel = [r for r in res if num(r, "ratio") == ratio and plate_of(r) == plate]
            if not sel:
                continue
            for m, mu in enumerate(mus):
                for used in (True, False):
                    pts = [r for r in sel if num(r, "mu") == mu and (r["excluded"] == "") == used]
                    if not pts:
                        continue
                    ax.errorbar([num(r, "Bo_sin") for r in pts], [num(r, "Ca") for r in pts],
                                xerr=[num(r, "u_Bo_sin") for r in pts], yerr=[num(r, "u_Ca") for r in pts],
                                fmt=markers[m % len(markers)], color=colour, mfc=colour if used else "none",
                                ms=6, capsize=2, lw=0.8,
                                label=f"{plate}, mu = {mu:g}" + ("" if used else " (excluded)"))
            for f in fits:
                if f["plate"] == plate and float(f["ratio"]) == ratio and f["mu"] == "all" and f["gamma"]:
                    g, d = float(f["gamma"]), float(f["dtheta"])
                    xs = [d / g, max(num(r, "Bo_sin") for r in sel)]
                    ax.plot(xs, [g * x - d for x in xs], "-", color=colour, lw=1,
                            label=f"{plate} fit: gamma = {g:.3g}, dtheta = {d:.3g}, R2 = {float(f['r2']):.3f}")
        ax.axhline(0, color="0.6", lw=0.5)
        ax.set_title(f"s_sf/s_ff = {ratio:g} (theta = {theta:.0f} deg)")
        ax.set_xlabel("Bo sin(alpha)")
        ax.set_ylabel("Ca")
        ax.legend(fontsize=6)
    for k in range(len(ratios), rws * cols):
        axes[k // cols][k % cols].axis("off")
    fig.tight_layout()
    fig.savefig(os.path.join(assets, "ca-bo.png"), dpi=110)
    plt.close(fig)

    # flow-regime map: maximum Re per wettability, dry and prewetted, marker = regime at that Re
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    shape_marker = {"rounded": "o", "cornered": "^", "rivulet": "s", "pinned": "x"}
    for plate, colour in plate_colours:
        sel = [g for g in regimes if g["plate"] == plate]
        sel.sort(key=lambda g: float(g["ratio"]))
        if not sel:
            continue
        xs = [float(g["theta"]) for g in sel]
        ys = [float(g["re_max"]) for g in sel]
        ax.plot(xs, ys, "-", color=colour, lw=0.8, label=plate)
        for g, x, y in zip(sel, xs, ys):
            shape = g["regime"].split(" + ")[0]
            ax.plot([x], [y], shape_marker.get(shape, "*"), color=colour, ms=8,
                    mfc="none" if "trailing film" not in g["regime"] else colour)
            ax.annotate(g["regime"], (x, y), textcoords="offset points", xytext=(4, 4), fontsize=6)
    for s, mk in shape_marker.items():
        ax.plot([], [], mk, color="k", mfc="none", label=s)
    ax.plot([], [], "o", color="k", label="filled: trailing film")
    ax.set_xlabel("static contact angle theta (deg)")
    ax.set_ylabel("maximum Re = rho v V^(1/3) / mu")
    ax.set_yscale("log")
    ax.invert_xaxis()
    ax.legend(fontsize=7)
    ax.set_title("Flow regimes (largest Re per wettability)")
    fig.tight_layout()
    fig.savefig(os.path.join(assets, "regimes.png"), dpi=110)
    plt.close(fig)

    # trailing films: the final state of dry runs at the largest alpha and the lowest mu, increasing s_sf
    dry = [r for r in res if num(r, "film") == 0]
    if dry:
        amax = max(num(r, "alpha") for r in dry)
        sel = sorted([r for r in dry if num(r, "alpha") == amax and num(r, "mu") == mus[0]],
                     key=lambda r: num(r, "ratio"))
        if sel:
            fig, axes = plt.subplots(1, len(sel), figsize=(3.0 * len(sel), 4.6), squeeze=False)
            for ax, r in zip(axes[0], sel):
                pts = rows(os.path.join(out, "runs", r["id"], "final.csv"))
                colour = {"2": "tab:blue", "1": "tab:cyan", "0": "tab:orange"}
                for part, label in (("0", "left behind"), ("1", "rim"), ("2", "body")):
                    p = [q for q in pts if q["part"] == part]
                    ax.scatter([float(q["dy"]) for q in p], [float(q["dx"]) for q in p], s=2, c=colour[part],
                               label=label)
                ax.set_aspect("equal")
                ax.set_title(f"{plate_of(r)}, s_sf/s_ff = {num(r, 'ratio'):g}\n{r['shape']}, film {100 * num(r, 'left_fraction'):.1f} %",
                             fontsize=8)
                ax.set_xlabel("y - y_c (h)")
                ax.set_ylabel("downhill x - x_c (h)")
            axes[0][0].legend(fontsize=6, markerscale=3)
            fig.suptitle(f"final states, dry plate, alpha = {amax:g} deg, mu = {mus[0]:g}", fontsize=9)
            fig.tight_layout()
            fig.savefig(os.path.join(assets, "films.png"), dpi=110)
            plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
