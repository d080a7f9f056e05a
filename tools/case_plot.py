"""What the suites' plot scripts share (verification_plot.py, manufactured_plot.py): reading a case's
CSV tables and drawing one two-panel figure per CASE.json. Debian's /usr/bin/python3 with matplotlib."""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def table(folder, name):
    """A CSV written by verify::Table: '#' provenance lines, a header, numeric rows (empty cells: NaN)."""
    with open(os.path.join(folder, name)) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    head, body = rows[0], rows[1:]
    return {h: [float(r[i]) if i < len(r) and r[i] != "" else float("nan") for r in body] for i, h in enumerate(head)}


def groups(t, key):
    out = {}
    for i, k in enumerate(t[key]):
        out.setdefault(k, []).append(i)
    return out


def main(plots):
    """SCRIPT CASE.json OUT.png: draws plots[case] into a two-panel figure titled with the verdict."""
    case_file, out = sys.argv[1], sys.argv[2]
    with open(case_file) as f:
        case = json.load(f)
    folder = os.path.dirname(os.path.abspath(case_file))
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    plots[case["case"]](folder, ax)
    fig.suptitle("%s (%s): %s" % (case["case"], case["mode"], "pass" if case["pass"] else "FAIL"))
    fig.tight_layout()
    fig.savefig(out, dpi=110)
