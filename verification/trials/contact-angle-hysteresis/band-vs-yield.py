#!/usr/bin/python3
"""The gap between the contact-angle case's two drops per point, against what a yield stress can hold.

Usage: band-vs-yield.py [verification/results/contact-angle-points.csv]

A drop whose fluid has a yield stress tau_y rests at any angle where the unbalanced Young force per unit
length of contact line, sigma |cos theta - cos theta_e|, is carried by the solid over a region about
the drop's height H across. So the band of resting angles spans about
    |delta cos theta| ~ tau_y H / sigma.
tau_y: the fluid-state case's lower bound at T* = 3e-6 (nothing flowed up to tau = 0.02915,
docs/reports/verification.md). sigma: the slab's sigma at s_ff = 0.18 (data/surface-tension-calibration.csv).
H: the spherical cap of the drop's volume at the point's mean angle. The gap measured cannot exceed
what the placements span (caps placed 10 degrees above and below the expected angle), so the last
column shows that span: where the gap equals it, both drops stayed where they were put.
Prints a Markdown table.
"""
import csv
import math
import sys

TAU_Y = 0.02915  # lower bound, fluid-state case (T* = 3e-6)
SIGMA = 0.254992870024  # slab, s_ff = 0.18


def cap_height(R, theta_deg):
    c = math.cos(math.radians(theta_deg))
    rc = R * (4.0 / (2.0 - 3.0 * c + c ** 3)) ** (1.0 / 3.0)
    return rc * (1.0 - c)


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "verification/results/contact-angle-points.csv"
    rows = [r for r in csv.DictReader(line for line in open(path) if not line.startswith("#"))]
    print("| R (h) | s_sf/s_ff | placed at (deg) | theta above / below (deg) | gap cos(below) - cos(above) "
          "| tau_y H / sigma | span of the placements in cos |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        R, q = float(r["R"]), float(r["ratio"])
        ta, tb = float(r["theta_above"]), float(r["theta_below"])
        sa, sb = float(r["start_above"]), float(r["start_below"])
        gap = math.cos(math.radians(tb)) - math.cos(math.radians(ta))
        H = cap_height(R, 0.5 * (ta + tb))
        span = math.cos(math.radians(sb)) - math.cos(math.radians(sa))
        print("| %g | %g | %g / %g | %.2f / %.2f | %.3f | %.3f | %.3f |"
              % (R, q, sa, sb, ta, tb, gap, TAU_Y * H / SIGMA, span))


if __name__ == "__main__":
    main()
