#!/usr/bin/env python3
"""Compares two captures of tools/capture_outputs.sh byte for byte, after replacing only the provenance
that must differ between two builds and two checkouts: the version hash, the source, output and program
paths, the start time; of a checkpoint, its embedded scene text is compared after the same replacements
and the rest raw, except the trailing 8-byte checksum, which covers the scene text. Of a suite's CASE.json,
the wall-clock fields ("seconds", "provenance") are left out; what remains must be equal, so a wall time
inside a note is reported too (the study's results are timings: expect those).

usage: compare_outputs.py OLD NEW OLD_SOURCE_DIR NEW_SOURCE_DIR
       compare_outputs.py --self-test
Prints each file that differs or is missing, then a count; exits 1 if any differs.
"""
import json
import os
import re
import sys
import tempfile


def normalise(data, out_dir, src_dir):
    data = data.replace(out_dir.encode(), b"<OUT>").replace(src_dir.encode(), b"<SRC>")
    data = re.sub(rb"(pfsph version:? *)[0-9a-f]{7,40}(-dirty)?", rb"\1<VER>", data)
    data = re.sub(rb"(started \(UTC\):? *)[^\n\"<]*", rb"\1<T>", data)
    data = re.sub(rb"[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9:]{8}Z", rb"<UTC>", data)
    return data


def strip_json(x):
    if isinstance(x, dict):
        return {k: strip_json(v) for k, v in x.items() if k not in ("seconds", "provenance")}
    if isinstance(x, list):
        return [strip_json(v) for v in x]
    return x


def same_checkpoint(a, b, norm_a, norm_b):
    # magic, format, step, time, dt, settling end, seed (52 bytes); u64 length + scene text; state; checksum
    la, lb = int.from_bytes(a[52:60], "little"), int.from_bytes(b[52:60], "little")
    return (a[:52] == b[:52] and a[60 + la:-8] == b[60 + lb:-8] and
            norm_a(a[60:60 + la]) == norm_b(b[60:60 + lb]))


def same_file(po, pn, old, new, old_src, new_src):
    name = os.path.basename(po)
    if name.endswith(".json"):
        with open(po) as fa, open(pn) as fb:
            return strip_json(json.load(fa)) == strip_json(json.load(fb))
    with open(po, "rb") as fa, open(pn, "rb") as fb:
        a, b = fa.read(), fb.read()
    norm_a = lambda d: normalise(d, old, old_src)  # noqa: E731
    norm_b = lambda d: normalise(d, new, new_src)  # noqa: E731
    if name.endswith(".pfc"):
        return same_checkpoint(a, b, norm_a, norm_b)
    a, b = norm_a(a), norm_b(b)
    if name.endswith(".csv"):  # a suite table's first line names the version and the mode
        a = b"\n".join(l for l in a.split(b"\n") if not l.startswith(b"# pfsph "))
        b = b"\n".join(l for l in b.split(b"\n") if not l.startswith(b"# pfsph "))
    return a == b


def compare(old, new, old_src, new_src, out=print):
    bad = n = 0
    for root, _, files in os.walk(old, followlinks=True):
        for f in sorted(files):
            if f.endswith((".png", ".log")):
                continue
            po = os.path.join(root, f)
            rel = os.path.relpath(po, old)
            pn = os.path.join(new, rel)
            n += 1
            if not os.path.exists(pn):
                out("MISSING " + rel)
                bad += 1
            elif not same_file(po, pn, old, new, old_src, new_src):
                out("DIFFER " + rel)
                bad += 1
    out(f"{n} files compared, {bad} differ")
    return bad


def self_test():
    with tempfile.TemporaryDirectory() as t:
        a, b = os.path.join(t, "a"), os.path.join(t, "bb")
        for d, src, ver in ((a, "/src/one", "d2eb3c9"), (b, "/src/other-checkout", "c7cfef7")):
            os.makedirs(os.path.join(d, "run"))
            with open(os.path.join(d, "run", "series.csv"), "w") as f:
                f.write(f"# pfsph version: {ver}\n# scene: {src}/scenes/demo.toml\n# output: {d}/run\nstep,E\n1,0.5\n")
            with open(os.path.join(d, "case.json"), "w") as f:
                json.dump({"seconds": len(src), "checks": [{"value": 1.25}]}, f)
        lines = []
        if compare(a, b, "/src/one", "/src/other-checkout", lines.append) != 0:
            print("self-test: equal captures reported different:", lines)
            return 1
        with open(os.path.join(b, "run", "series.csv"), "a") as f:
            f.write("2,0.5000000000000001\n")  # one more row: a changed result
        with open(os.path.join(b, "case.json"), "w") as f:
            json.dump({"seconds": 1, "checks": [{"value": 1.2500000000000002}]}, f)
        lines = []
        if compare(a, b, "/src/one", "/src/other-checkout", lines.append) != 2:
            print("self-test: a changed series and a changed check were not both reported:", lines)
            return 1
    print("self-test: equal captures compare equal; a changed row and a changed value are reported")
    return 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) != 5:
        print(__doc__)
        return 2
    return 1 if compare(*argv[1:5]) else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
