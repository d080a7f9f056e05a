#!/usr/bin/python3
"""What holds the critical-angle case's drops: critical_angle_hold.py [FOLDER] (default verification/results).

Reads critical-angle-points.csv and critical-angle-series.csv (written by `pfsph verify critical-angle`)
and prints two Markdown tables for docs/ (verification/fragments/critical-angle.md quotes them):

1. At each critical state: the measured local angle ratio, eq. 10's ratio, and the Furmidge balance
   M g sin(alpha) = k sigma w (cos theta_R - cos theta_A) (k = 24/pi^3) read both ways: F_local, the share
   of the weight's downhill component that the measured local angles can hold, F_eq10, the share that
   eq. 10's angles would hold (theta_A the measured one, theta_R = eq. 10's ratio times it), and
   q_needed, the ratio theta_R/theta_A at which the angles alone would hold the drop. F_eq10 near 1
   says eq. 10 and Furmidge agree for this drop, so a drop whose angles carry its weight would meet
   eq. 10; F_local well below 1 says the angles do not carry it, and then the rest of the hold
   (1 - F_local) is the walls' force that is not capillary.
2. Over the inclinations below the critical one (the drop at rest or creeping): the share of the walls'
   hold within 1 h of the contact line, and the centre of mass's downhill shift per inclination (h),
   which tells a drop held by a yield stress (shifts near zero until the onset) from one that slides
   at any inclination (shift growing like sin alpha from the first degrees).

All numbers come from the two files; nothing is fitted. The weight's downhill component at an
inclination alpha below the critical alpha_c is M g sin(alpha): M g is taken from the critical state
as the walls' mean hold there divided by the case's hold ratio (the points table's `hold`).
"""
import math
import os
import sys

from case_plot import table

K = 24.0 / math.pi ** 3


def eq10(b):
    return 0.01 * b * b - 0.155 * b + 0.97


def label(p, i):
    s = "R = %g, s_sf/s_ff = %g" % (p["R"][i], p["ratio"][i])
    if p["kT"][i] > 0:
        s += ", T* = %g" % p["kT"][i]
    if p["wall_jitter"][i] > 0:
        s += ", jitter %g d" % p["wall_jitter"][i]
    if p["wall_spacing"][i] != 1:
        s += ", wall spacing %g a" % p["wall_spacing"][i]
    if p["g"][i] != 8e-4:
        s += ", g = %g" % p["g"][i]
    return s


def same_state(p, i, s, j):
    return all(p[k][i] == s[k][j] for k in ("R", "ratio", "kT", "wall_jitter", "wall_spacing", "g"))


def critical_table(p):
    out = ["| state | α_c [°] | Bo′ | θ_A, θ_R local [°] | θ_R/θ_A local | eq. 10 | F_local | F_eq10 | "
           "q_needed | hold | line share |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for i in range(len(p["R"])):
        if math.isnan(p["alpha"][i]):
            continue
        ta, tr = p["theta_A_local"][i], p["theta_R_local"][i]
        ca, cr = math.cos(math.radians(ta)), math.cos(math.radians(tr))
        f = p["furmidge_local"][i]
        q10 = eq10(p["bo_prime"][i])
        # k sigma w / (M g sin alpha) from the measured angles' Furmidge share
        scale = f / (cr - ca) if cr != ca else float("nan")
        f10 = scale * (math.cos(math.radians(q10 * ta)) - ca)
        c_need = ca + 1.0 / scale if scale > 0 else float("nan")
        q_need = math.degrees(math.acos(c_need)) / ta if -1.0 <= c_need <= 1.0 else float("nan")
        out.append("| %s | %g | %.2f | %.1f, %.1f | %.3f ± %.3f | %.3f | %.2f | %.2f | %.3f | %.2f ± %.2f | %.2f |" % (
            label(p, i), p["alpha"][i], p["bo_prime"][i], ta, tr, tr / ta, p["ratio_local_err"][i], q10, f, f10,
            q_need, p["hold"][i], p["hold_err"][i], p["line_share"][i]))
    return "\n".join(out)


def static_table(p, s):
    out = ["| state | line share at α_c/2 | line share at α_c | hold at α_c/2 | shift at α_c/2 [h] | "
           "shift at α_c [h] | shift at the onset [h] |",
           "|---|---|---|---|---|---|---|"]
    n = len(s["R"])
    for i in range(len(p["R"])):
        ac = p["alpha"][i]
        if math.isnan(ac):
            continue
        rows = [j for j in range(n) if same_state(p, i, s, j)]
        by_alpha = {}
        for j in rows:
            by_alpha.setdefault(s["alpha"][j], []).append(j)

        def frames(a):  # the inclination's frames without its first (taken one step after alpha rose)
            return by_alpha.get(a, [])[1:]

        def mean(v):
            v = [x for x in v if not math.isnan(x)]
            return sum(v) / len(v) if v else float("nan")

        def shift(a):  # centre of mass from this inclination's first frame to the next one's
            now, nxt = by_alpha.get(a, []), by_alpha.get(a + 1, [])
            return s["com_x"][nxt[0]] - s["com_x"][now[0]] if now and nxt else float("nan")

        hold_c = mean([s["hold"][j] for j in frames(ac)])
        mg = hold_c / p["hold"][i] / math.sin(math.radians(ac))
        half = float(round(ac / 2))
        share = lambda a: mean([s["hold_line"][j] for j in frames(a)]) / mean([s["hold"][j] for j in frames(a)])
        hold_half = mean([s["hold"][j] for j in frames(half)]) / (mg * math.sin(math.radians(half)))
        out.append("| %s | %.2f (α = %g°) | %.2f | %.2f | %.4f | %.4f | %.3f |" % (
            label(p, i), share(half), half, share(ac), hold_half, shift(half), shift(ac), shift(ac + 1)))
    return "\n".join(out)


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else "verification/results"
    p = table(folder, "critical-angle-points.csv")
    s = table(folder, "critical-angle-series.csv")
    print("Critical states (%s):\n" % os.path.join(folder, "critical-angle-points.csv"))
    print(critical_table(p))
    print("\nBelow the critical inclination (%s):\n" % os.path.join(folder, "critical-angle-series.csv"))
    print(static_table(p, s))


if __name__ == "__main__":
    main()
