#!/usr/bin/python3
"""Plot of one accuracy-cost case: study_plot.py CASE.json OUT.png.

Every case writes CASE-points.csv (curve, setting, error, error_err, seconds). Left: the work-precision
plot, relative error (log) against wall time (log), one curve per knob, with the 1 %, 5 % and 10 %
levels; right: the error against the knob's setting. Run by `pfsph study` with Debian's
/usr/bin/python3 (python3-matplotlib).
"""
import json
import math
import os
import sys

from case_plot import groups, main, table


def draw(name):
    def plot(folder, ax):
        f = os.path.join(folder, name + "-points.csv")
        t = table(folder, name + "-points.csv")
        legend = [line for line in open(f) if line.startswith("# curves:")]
        labels = {}
        if legend:
            for part in legend[0][len("# curves:"):].strip().split("; "):
                k, _, v = part.partition(" = ")
                labels[float(k)] = v
        for curve, idx in groups(t, "curve").items():
            pts = [i for i in idx if t["error"][i] > 0 and math.isfinite(t["error"][i])]
            if not pts:
                continue
            lab = labels.get(curve, str(curve))
            ax[0].errorbar([t["seconds"][i] for i in pts], [t["error"][i] for i in pts],
                           yerr=[min(t["error_err"][i], 0.9 * t["error"][i]) for i in pts], fmt="o-", label=lab)
            ax[1].errorbar([max(t["setting"][i], 1e-9) for i in pts], [t["error"][i] for i in pts],
                           yerr=[min(t["error_err"][i], 0.9 * t["error"][i]) for i in pts], fmt="o-", label=lab)
        for a in ax:
            a.set_yscale("log")
            for level in (0.01, 0.05, 0.10):
                a.axhline(level, color="k", lw=0.5, ls=":")
            a.set_ylabel("relative error")
            a.legend(fontsize=7)
        ax[0].set_xscale("log")
        ax[0].set_xlabel("wall time of the run (s)")
        ax[0].set_title("work-precision (dotted: 1 %, 5 %, 10 %)")
        ax[1].set_xscale("log")
        ax[1].set_xlabel("setting (R in h, dt in t, steps, or index)")
        ax[1].set_title("error against the knob")
    return plot


if __name__ == "__main__":
    with open(sys.argv[1]) as f:
        name = json.load(f)["case"]
    main({name: draw(name)})
