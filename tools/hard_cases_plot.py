#!/usr/bin/python3
"""Plot of one hard case: hard_cases_plot.py CASE.json OUT.png.

Every case writes CASE-series.csv (one row per sample and run: energy change in units of N m (0.01 c)^2/2,
Mach number, density range). The left panel shows the energy change of each run against time, the right
panel its Mach number; the timestep and mach cases show their sweeps on the right instead. Run by
`pfsph hard-cases` with Debian's /usr/bin/python3 (python3-matplotlib).
"""
import json
import os
import sys

from case_plot import groups, main, table


def runs(folder, name):
    t = table(folder, name + "-series.csv")
    with open(os.path.join(folder, name + "-series.csv")) as f:
        legend = [line for line in f if line.startswith("# runs:")]
    labels = {}
    if legend:
        for part in legend[0][len("# runs:"):].strip().split("; "):
            k, _, v = part.partition(" = ")
            labels[float(k)] = v
    return t, labels


def energy_panel(ax, t, labels):
    for run, idx in groups(t, "run").items():
        ax.plot([t["t"][i] for i in idx], [t["e_rise"][i] for i in idx], label=labels.get(run, str(run)))
    ax.set_yscale("symlog", linthresh=1.0)
    ax.axhline(1.0, color="k", lw=0.6, ls=":")
    ax.set_xlabel("t")
    ax.set_ylabel("E(t) - E(0)  [N m (0.01 c)^2 / 2]")
    ax.set_title("total energy (gate: no gain above 1 unit)")
    ax.legend(fontsize=6)


def mach_panel(ax, t, labels):
    for run, idx in groups(t, "run").items():
        ax.plot([t["t"][i] for i in idx], [t["mach"][i] for i in idx], label=labels.get(run, str(run)))
    ax.axhline(0.1, color="k", lw=0.6, ls=":")
    ax.set_yscale("log")
    ax.set_xlabel("t")
    ax.set_ylabel("max |v| / c")
    ax.set_title("Mach number (warning at 0.1)")
    ax.legend(fontsize=6)


def generic(name):
    def draw(folder, ax):
        t, labels = runs(folder, name)
        energy_panel(ax[0], t, labels)
        mach_panel(ax[1], t, labels)
    return draw


def timestep(folder, ax):
    t, labels = runs(folder, "timestep")
    energy_panel(ax[0], t, labels)
    tr = table(folder, "timestep-trials.csv")
    ok = [i for i, s in enumerate(tr["stable"]) if s > 0]
    bad = [i for i, s in enumerate(tr["stable"]) if s == 0]
    ax[1].semilogy([tr["dt_over_bound"][i] for i in ok], [max(tr["mach_max"][i], 1e-6) for i in ok], "go",
                   label="stable")
    ax[1].semilogy([tr["dt_over_bound"][i] for i in bad], [max(tr["mach_max"][i], 1e-6) for i in bad], "rx",
                   label="unstable")
    ax[1].axvline(1.0, color="k", lw=0.6, ls=":")
    ax[1].set_xlabel("dt / model.md §9 bound")
    ax[1].set_ylabel("max Mach over the trial")
    ax[1].set_title("stability trials (bisection)")
    ax[1].legend(fontsize=7)


def mach(folder, ax):
    t, labels = runs(folder, "mach")
    mach_panel(ax[0], t, labels)
    m = table(folder, "mach-speeds.csv")
    fin = [i for i, f in enumerate(m["finished"]) if f > 0]
    stop = [i for i, f in enumerate(m["finished"]) if f == 0]
    ax[1].loglog([m["g"][i] for i in fin], [m["mach_flow"][i] for i in fin], "go", label="held")
    ax[1].loglog([m["g"][i] for i in stop], [m["mach_flow"][i] for i in stop], "rx", label="stopped by a guard")
    ax[1].axhline(0.1, color="k", lw=0.6, ls=":")
    ax[1].set_xlabel("g (the paper's: 1.1e-4)")
    ax[1].set_ylabel("max Mach after settling")
    ax[1].set_title("sliding drop, mu = 0.01, alpha = 45")
    ax[1].legend(fontsize=7)


if __name__ == "__main__":
    with open(sys.argv[1]) as f:
        name = json.load(f)["case"]
    special = {"timestep": timestep, "mach": mach}
    main({name: special.get(name, generic(name))})
