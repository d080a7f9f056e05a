#!/usr/bin/python3
"""Plot of one verification case: verification_plot.py CASE.json OUT.png.

Reads the case's CSV files (listed in CASE.json, next to it) and draws the figure the report shows.
Run by `pfsph verify` with Debian's /usr/bin/python3 (python3-matplotlib, python3-numpy).
"""
import math

from case_plot import groups, main, table  # noqa: F401 (shared with the other suite)


def young_laplace(folder, ax):
    d = table(folder, "young-laplace-drops.csv")
    x = [1.0 / r for r in d["R_eq"]]
    ax[0].errorbar(x, d["P0"], yerr=d["P0_err"], fmt="o", label="drops: virial P0")
    c = table(folder, "young-laplace-calibration.csv")
    i = c["s_ff"].index(0.18) if 0.18 in c["s_ff"] else 0
    s = c["sigma"][i]
    xs = [0.0, max(x) * 1.1]
    ax[0].plot(xs, [2 * s * v for v in xs], "k--", label="2σ/R, σ from the slab = %.4f" % s)
    ax[0].set_xlabel("1/R_eq [1/h]")
    ax[0].set_ylabel("ΔP [m/(h t²)]")
    ax[0].set_xlim(left=0)
    ax[0].set_ylim(bottom=0)
    ax[0].legend()
    ax[0].set_title("Young–Laplace")
    ax[1].errorbar(c["s_ff"], c["sigma"], yerr=c["sigma_err"], fmt="o-", label="slab σ")
    ax[1].plot(c["s_ff"], [1.46 * v for v in c["s_ff"]], "k:", label="Kirkwood–Buff 1.46 s_ff")
    ax[1].axhline(0.25, color="grey", lw=0.8, label="paper σ = 0.25")
    ax[1].set_xlabel("s_ff")
    ax[1].set_ylabel("σ [m/t²]")
    ax[1].legend()
    ax[1].set_title("calibration σ(s_ff)")


def contact_angle(folder, ax):
    d = table(folder, "contact-angle-points.csv")
    colours = ["C0", "C1", "C2", "C3"]
    for k, (R, idx) in enumerate(groups(d, "R").items()):
        c = colours[k % len(colours)]
        q = [d["ratio"][i] for i in idx]
        # the band between the drop placed above and the drop placed below: where a drop rests at T* = 0
        ax[0].fill_between(q, [d["theta_below"][i] for i in idx], [d["theta_above"][i] for i in idx], color=c,
                           alpha=0.2)
        ax[0].errorbar(q, [d["theta"][i] for i in idx], yerr=[d["u"][i] for i in idx], fmt="o-", color=c, ms=3,
                       label="T* = 0, R = %g h (band: placed above / below)" % R)
    try:
        liq = table(folder, "contact-angle-liquid.csv")
        for k, (R, idx) in enumerate(groups(liq, "R").items()):
            ax[0].errorbar([liq["ratio"][i] for i in idx], [liq["theta"][i] for i in idx],
                           yerr=[liq["u"][i] for i in idx], fmt="s", mfc="none", color=colours[k % len(colours)],
                           label="liquid T* = 1e-3, R = %g h" % R)
    except (OSError, KeyError):
        pass
    ax[0].axhspan(25, 110, color="grey", alpha=0.1, label="paper's 25°–110°")
    ax[0].set_xlabel("s_sf / s_ff")
    ax[0].set_ylabel("θ (sphere fit) [deg]")
    ax[0].legend(fontsize=6)
    ax[0].set_title("static contact angle, Bo = 1")
    s = table(folder, "contact-angle-series.csv")
    radii = sorted(set(s["R"]))
    seen, run = set(), []
    rows = list(range(len(s["time"])))
    for n, i in enumerate(rows):
        run.append(i)
        nxt = rows[n + 1] if n + 1 < len(rows) else None
        same = nxt is not None and all(s[c][nxt] == s[c][i] for c in ("R", "ratio", "start"))
        if same:
            continue
        R = s["R"][i]  # one line per drop (its rows are contiguous: the drops run one after another)
        ax[1].plot([s["time"][r] for r in run], [s["theta_fit"][r] for r in run], lw=0.6,
                   color=colours[radii.index(R) % len(colours)], label=None if R in seen else "R = %g h" % R)
        seen.add(R)
        run = []
    ax[1].set_xlabel("t")
    ax[1].set_ylabel("θ (sphere fit) [deg]")
    ax[1].set_title("every drop, from its placement")
    ax[1].legend(fontsize=6)


def thermostat(folder, ax):
    s = table(folder, "thermostat-series.csv")
    for run, idx in groups(s, "run").items():
        i0 = idx[0]
        lab = "T* = %.0e%s dt = %g" % (s["kT"][i0], " paper" if s["paper"][i0] else "", s["dt"][i0])
        ax[0].plot([s["time"][i] for i in idx], [s["T_over_Tstar"][i] for i in idx], lw=0.6, label=lab)
    ax[0].axhline(1.0, color="k", lw=0.8)
    ax[0].axhline(10 / 9, color="k", ls="--", lw=0.8)
    ax[0].set_ylim(0.8, 1.4)
    ax[0].set_xlabel("t")
    ax[0].set_ylabel("T_kin / T*")
    ax[0].legend(fontsize=6)
    ax[0].set_title("kinetic temperature (cf. paper Fig. 7)")
    m = table(folder, "thermostat-summary.csv")
    lab = ["%.0e%s\ndt=%g" % (m["kT"][i], " P" if m["paper"][i] else "", m["dt"][i]) for i in range(len(m["kT"]))]
    ax[1].errorbar(range(len(lab)), m["T_over_Tstar"], yerr=[3 * e for e in m["err"]], fmt="o")
    ax[1].set_xticks(range(len(lab)))
    ax[1].set_xticklabels(lab, fontsize=6)
    ax[1].axhline(1.0, color="k", lw=0.8, label="consistent: 1")
    ax[1].axhline(10 / 9, color="k", ls="--", lw=0.8, label="paper: 10/9")
    ax[1].set_ylabel("plateau T_kin / T* (±3 s.e.)")
    ax[1].legend(fontsize=7)


def diffusion(folder, ax):
    m = table(folder, "diffusion-msd.csv")
    for kT, idx in groups(m, "kT").items():
        ax[0].plot([m["lag"][i] for i in idx], [m["msd"][i] for i in idx], label="T* = %.0e" % kT)
    ax[0].set_xlabel("lag t")
    ax[0].set_ylabel("MSD [h²]")
    ax[0].legend(fontsize=7)
    ax[0].set_title("mean-square displacement (cf. Fig. 8)")
    s = table(folder, "diffusion-summary.csv")
    ax[1].errorbar(s["kT"], s["D"], yerr=s["D_err"], fmt="o", label="measured D")
    ax[1].plot(s["kT"], s["D_meanfield"], "k--", label="mean field kT n/(2μ 18.0)")
    ax[1].set_xlabel("T*")
    ax[1].set_ylabel("D [h²/t]")
    ax[1].set_xlim(left=0)
    ax[1].set_ylim(bottom=0)
    ax[1].legend(fontsize=7)
    ax[1].set_title("D against T* (cf. Fig. 9)")


def critical_angle(folder, ax):
    p = table(folder, "critical-angle-points.csv")
    b = [i / 50 * 3.0 for i in range(51)]
    ax[0].plot(b, [0.01 * v * v - 0.155 * v + 0.97 for v in b], "k-", label="ElSherbini–Jacobi fit (eq. 10)")
    ax[0].fill_between(b, [0.01 * v * v - 0.155 * v + 0.92 for v in b], [0.01 * v * v - 0.155 * v + 1.02 for v in b],
                       color="grey", alpha=0.15, label="±0.05 (gate)")
    n = len(p["R"])
    held = [i for i in range(n) if not math.isnan(p["alpha"][i])]

    def kind(i):
        if "g" in p and p["g"][i] != 8e-4:
            return "paper g = 1.64e-4"
        if p["wall_jitter"][i] > 0 or p["wall_spacing"][i] != 1:
            return "other walls"
        if p["kT"][i] >= 1e-4:
            return "liquid T* = 1e-3"
        return "noise T* = 3e-6" if p["kT"][i] > 0 else "T* = 0"
    colours = {"T* = 0": "tab:blue", "noise T* = 3e-6": "tab:orange", "liquid T* = 1e-3": "tab:red",
               "other walls": "tab:green", "paper g = 1.64e-4": "tab:purple"}
    for k, c in colours.items():
        idx = [i for i in held if kind(i) == k]
        if not idx:
            continue
        ax[0].errorbar([p["bo_prime"][i] for i in idx], [p["ratio_RA_local"][i] for i in idx],
                       yerr=[p["ratio_local_err"][i] for i in idx], fmt="o", color=c, label=k + ", local angles")
        ax[0].plot([p["bo_prime"][i] for i in idx], [p["ratio_RA"][i] for i in idx], "x", color=c,
                   label=k + ", half-dome fits")
    ax[0].set_xlabel("Bo'")
    ax[0].set_ylabel("θ_R / θ_A")
    ax[0].legend(fontsize=6)
    ax[0].set_title("critical angles (cf. Figs. 4, 10)")
    # what holds the drop: the walls' hold (units of M g sin α) split at 1 h from the contact line
    labels = []
    for j, i in enumerate(held):
        hold, share = p["hold"][i], p["line_share"][i]
        ax[1].bar(j, hold * share, color="tab:blue", label="within 1 h of the contact line" if j == 0 else None)
        ax[1].bar(j, hold * (1 - share), bottom=hold * share, color="tab:gray",
                  label="under the base's interior" if j == 0 else None)
        ax[1].plot(j, p["furmidge_local"][i], "r_", ms=14, mew=2,
                   label="Furmidge k σ w (cos θ_R − cos θ_A), local" if j == 0 else None)
        tag = "R%g q%g" % (p["R"][i], p["ratio"][i])
        if p["kT"][i] > 0:
            tag += " T%g" % p["kT"][i]
        if p["wall_jitter"][i] > 0:
            tag += " j%g" % p["wall_jitter"][i]
        if p["wall_spacing"][i] != 1:
            tag += " a×%g" % p["wall_spacing"][i]
        if "g" in p and p["g"][i] != 8e-4:
            tag += " g%g" % p["g"][i]
        labels.append(tag)
    ax[1].axhline(1.0, color="k", lw=0.8)
    ax[1].set_xticks(range(len(labels)))
    ax[1].set_xticklabels(labels, rotation=60, fontsize=6, ha="right")
    ax[1].set_ylabel("uphill force / (M g sin α)")
    ax[1].legend(fontsize=6)
    ax[1].set_title("the walls' hold at the critical state")


def backend_agreement(folder, ax):
    s = table(folder, "backend-agreement-series.csv")
    for q, axis, lab in ((0.0, ax[0], "θ [deg]"), (1.0, ax[1], "σ_R = R P0/2")):
        for b, name in ((0.0, "reference"), (1.0, "optimized")):
            idx = [i for i in range(len(s["time"])) if s["quantity"][i] == q and s["backend"][i] == b]
            axis.plot([s["time"][i] for i in idx], [s["value"][i] for i in idx], lw=0.8, label=name)
        axis.set_xlabel("t")
        axis.set_ylabel(lab)
        axis.legend()
    ax[0].set_title("sessile drop R = 1.5 h")
    ax[1].set_title("free drop R = 2 h")


def fluid_state(folder, ax):
    m = table(folder, "fluid-state-map.csv")
    colours = {0: "tab:blue", 1: "tab:orange", 2: "tab:red", 3: "tab:gray"}
    names = {0: "liquid", 1: "glass", 2: "crystal", 3: "mixed"}
    rows = sorted({(m["s_ff"][i], m["mu"][i], m["quenched"][i]) for i in range(len(m["kT"]))},
                  key=lambda r: (-r[0], r[1], r[2]))
    tiny = 3e-7  # where T* = 0 is drawn on the log axis
    seen = set()
    for y, row in enumerate(rows):
        for i in range(len(m["kT"])):
            if (m["s_ff"][i], m["mu"][i], m["quenched"][i]) != row:
                continue
            ph = int(m["phase"][i])
            still = m["stationary"][i] > 0.5
            ax[0].scatter([m["kT"][i] or tiny], [y], s=60, marker="s",
                          facecolors=colours[ph] if still else "none", edgecolors=colours[ph],
                          label=names[ph] if ph not in seen else None)
            seen.add(ph)
    ax[0].set_yticks(range(len(rows)))
    ax[0].set_yticklabels(["s_ff %.2g, μ %.2g, %s" % (r[0], r[1], "quench" if r[2] else "lattice") for r in rows],
                          fontsize=7)
    ax[0].set_xscale("log")
    ax[0].set_xlabel("T* (leftmost column: T* = 0)")
    ax[0].legend(fontsize=7, loc="upper left")
    ax[0].set_title("phase (Q6, MSD exponent); hollow: not stationary")
    d = table(folder, "fluid-state-msd.csv")
    for key, idx in groups(d, "kT").items():
        sel = [i for i in idx if d["s_ff"][i] == 0.18 and d["mu"][i] == 0.1 and d["quenched"][i] == 0 and d["msd"][i] > 1e-12]
        if sel:
            ax[1].loglog([d["lag"][i] for i in sel], [d["msd"][i] for i in sel], label="T* = %.0e" % key)
    ax[1].set_xlabel("lag t")
    ax[1].set_ylabel("MSD [h²]")
    ax[1].legend(fontsize=6)
    ax[1].set_title("MSD, s_ff = 0.18, μ = 0.1, lattice start")


PLOTS = {"young-laplace": young_laplace, "contact-angle": contact_angle, "thermostat": thermostat,
         "diffusion": diffusion, "critical-angle": critical_angle, "backend-agreement": backend_agreement,
         "fluid-state": fluid_state}


if __name__ == "__main__":
    main(PLOTS)
