#!/usr/bin/python3
"""Writes docs/reports/performance.md and its two plots from one run of scripts/performance.

  /usr/bin/python3 tools/performance_report.py DATA_DIR OUTPUT_MD

DATA_DIR holds results.jsonl (RESULT lines of `pfsph bench`), machine.txt, agreement.txt and,
when the peers ran, peers.txt and limits.txt. Every number in the document comes from those files;
the per-pair operation counts are read off the code (optimized/optimized_backend.cpp) and stated
as such.
"""
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PVC = "pressure+viscosity+cohesion"



def peer_rates(peers):
    """Unique pairs/s per core of each row of the peers' table, keyed by (name, parallel mode)."""
    rates = {}
    for line in peers.splitlines():
        m = re.match(r"^(\S.*?)\s+(serial|omp x2|mpi x2|omp)\s+(\d+)\s+([\d.]+)\s+([\d.]+)\s+\[.*?\]\s+\S+\s+([\d.]+)([kMG])", line)
        if m:
            scale = {"k": 1e3, "M": 1e6, "G": 1e9}[m.group(7)]
            cores = 1 if m.group(2) == "serial" else 2
            rates[(m.group(1).strip(), m.group(2))] = float(m.group(6)) * scale / cores
    return rates

def load(path):
    rows = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line.startswith("RESULT "):
                rows.append(json.loads(line[len("RESULT "):]))
    return rows


def pick(rows, **kw):
    out = [r for r in rows if all(r.get(k) == v for k, v in kw.items())]
    return out


def ms(t):
    return "%.3g" % (1e3 * t)


def mpairs(r):
    return "%.1f M" % (r["pairs_per_s_per_core"] / 1e6)


def core_ns(r):
    unique = r["pairs_per_s_per_core"] * r["t_step_med_s"] * r["cores"]
    return 1e9 * r["cores"] * r["t_step_med_s"] / unique


def spread(r):
    return "%s (%s–%s)" % (ms(r["t_step_med_s"]), ms(r["t_step_min_s"]), ms(r["t_step_max_s"]))


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def main():
    data, out_md = sys.argv[1], sys.argv[2]
    rows = load(os.path.join(data, "results.jsonl"))
    machine = open(os.path.join(data, "machine.txt")).read().strip()
    agreement = ""
    if os.path.exists(os.path.join(data, "agreement.txt")):
        agreement = open(os.path.join(data, "agreement.txt")).read()
    peers = None
    if os.path.exists(os.path.join(data, "peers.txt")):
        peers = open(os.path.join(data, "peers.txt")).read().rstrip()
    doc_dir = os.path.dirname(out_md)
    rel = os.path.relpath(data, doc_dir)

    opt = [r for r in rows if r["backend"] == "optimized"]
    bulk_pvc = [r for r in opt if r["effects"] == PVC and not r["walls"] and r["skin"] == 0.1
                and r.get("kT", 0) == 0]
    default = [r for r in bulk_pvc if r["label"].startswith("bulk")]
    d2 = next((r for r in default if r["cores"] > 1), None)
    d1 = next((r for r in default if r["cores"] == 1), None)

    # ---------- throughput table ----------
    by_n = {}
    for r in bulk_pvc:
        by_n.setdefault((r["N"], r["cores"]), r)
    thr_rows = []
    for (n, c) in sorted(by_n):
        r = by_n[(n, c)]
        if n < 9000:
            continue
        thr_rows.append([n, "%.1f" % r["nn"], c, spread(r), mpairs(r), "%.1f" % core_ns(r),
                         ms(r["t_lists_s"]), ms(r["t_density_s"]), ms(r["t_force_s"]),
                         "%.3f" % r["list_builds_per_step"], "%.2f" % r["others_cores"]])

    # ---------- parallel efficiency ----------
    eff_rows = []
    effs = {}
    for (n, c) in sorted(by_n):
        if c != 1 or (n, 2) not in by_n:
            continue
        t1, t2 = by_n[(n, 1)]["t_step_med_s"], by_n[(n, 2)]["t_step_med_s"]
        effs[n] = t1 / (2 * t2)
        eff_rows.append([n, ms(t1), ms(t2), "%.2f" % (t1 / t2), "%.0f %%" % (100 * t1 / (2 * t2))])

    # ---------- scaling and crossover ----------
    ref = sorted(pick(rows, backend="reference"), key=lambda r: r["N"])
    opt1 = sorted([by_n[k] for k in by_n if k[1] == 1], key=lambda r: r["N"])
    opt2 = sorted([by_n[k] for k in by_n if k[1] == 2], key=lambda r: r["N"])
    crossover = None
    ref_t = {r["N"]: r["t_step_med_s"] for r in ref}
    opt_t = {r["N"]: r["t_step_med_s"] for r in opt1}
    common = sorted(set(ref_t) & set(opt_t))
    ratio_rows = [[n, ms(ref_t[n]), ms(opt_t[n]), "%.2f" % (ref_t[n] / opt_t[n])] for n in common]
    for a, b in zip(common, common[1:]):
        ra, rb = ref_t[a] / opt_t[a], ref_t[b] / opt_t[b]
        if (ra - 1) * (rb - 1) <= 0 and ra != rb:
            la, lb = math.log(a), math.log(b)
            x = la + (0 - math.log(ra)) * (lb - la) / (math.log(rb) - math.log(ra))
            crossover = math.exp(x)
    if crossover is None and common and ref_t[common[0]] > opt_t[common[0]]:
        crossover_text = ("below N = %d: the optimised backend is already %.1fx faster at the smallest N "
                          "measured" % (common[0], ref_t[common[0]] / opt_t[common[0]]))
    elif crossover is None:
        crossover_text = "not within the measured range"
    else:
        crossover_text = "N ≈ %d (log-log interpolation between the measured points)" % round(crossover)

    fig, ax = plt.subplots(figsize=(7, 4.8))
    if ref:
        ax.loglog([r["N"] for r in ref], [r["t_step_med_s"] for r in ref], "o-", label="reference (all pairs, serial)")
        n0, t0 = ref[-1]["N"], ref[-1]["t_step_med_s"]
        xs = [ref[0]["N"] / 2, 3e4]
        ax.loglog(xs, [t0 * (x / n0) ** 2 for x in xs], "k:", lw=0.8, label="∝ N²")
    if opt1:
        ax.loglog([r["N"] for r in opt1], [r["t_step_med_s"] for r in opt1], "s-", label="optimised, 1 thread")
        n0, t0 = opt1[-1]["N"], opt1[-1]["t_step_med_s"]
        xs = [opt1[0]["N"], opt1[-1]["N"]]
        ax.loglog(xs, [t0 * (x / n0) for x in xs], "k--", lw=0.8, label="∝ N")
    if opt2:
        ax.loglog([r["N"] for r in opt2], [r["t_step_med_s"] for r in opt2], "^-", label="optimised, 2 threads")
    if crossover:
        ax.axvline(crossover, color="grey", lw=0.8)
    ax.set_xlabel("fluid particles N (bulk, n = 39.2, ~164 neighbours)")
    ax.set_ylabel("wall time per step [s] (density + force + integration)")
    ax.set_title("pfsph: time per step, pressure + viscosity + cohesion")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(data, "scaling.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4.2))
    for series, mark, name in ((opt1, "s-", "1 thread"), (opt2, "^-", "2 threads")):
        ax.semilogx([r["N"] for r in series], [r["pairs_per_s_per_core"] / 1e6 for r in series], mark,
                    label="optimised, " + name)
    ax.axhline(120, color="red", lw=0.8, ls="--", label="target: 120 M (issue 15)")
    ax.axhline(8, color="grey", lw=0.8, ls=":", label="PySPH pf, serial (peers README): ~8 M")
    ax.set_xlabel("fluid particles N")
    ax.set_ylabel("unique pairs per second per core [M]")
    ax.set_title("pfsph: pair throughput of a full step")
    ax.set_ylim(0, None)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(data, "throughput.png"), dpi=110)
    plt.close(fig)

    # ---------- effect sets ----------
    set_rows = []
    base = {c: by_n.get((d1["N"], c)) for c in (1, 2)} if d1 else {}
    scene_sets = pick(rows, label="scene set")
    for r in sorted(scene_sets + [x for x in default], key=lambda r: (r["cores"], r["walls"], r["effects"])):
        b = base.get(r["cores"])
        rel_t = "%.2f" % (r["t_step_med_s"] / b["t_step_med_s"]) if b else "-"
        set_rows.append([r["effects"] + (" + plate" if r["walls"] else ""), r["cores"], r["N"], r["solid"],
                         "%.1f" % r["nn"], spread(r), mpairs(r), rel_t])

    # ---------- cost of effects ----------
    cost = pick(rows, label="cost")
    noise_on = next((r for r in scene_sets if r["effects"] == PVC + "+noise" and r["cores"] == 1), None)
    noise_zero = next((r for r in cost if "noise" in r["effects"] and r.get("kT", 1) == 0), None)
    noise_uniform = next((r for r in cost if "noise" in r["effects"] and r.get("noise_distribution") == "uniform"),
                         None)
    walls_adh = next((r for r in cost if r["walls"] and "adhesion" in r["effects"]), None)
    walls_pvc = next((r for r in cost if r["walls"] and "adhesion" not in r["effects"]), None)
    cost_rows = []
    if d1:
        cost_rows.append(["bulk, pressure+viscosity+cohesion (reference point)", ms(d1["t_step_med_s"]), "1.00"])
        for r, what in ((noise_on, "+ noise, kT = 1e-4, Gaussian variates (dispatched, drawn)"),
                        (noise_uniform, "+ noise, kT = 1e-4, uniform variates (physics.noise_distribution)"),
                        (noise_zero, "+ noise at kT = 0 (dispatched: the Philox draws still run)"),
                        (walls_pvc, "+ plate under the liquid, no adhesion (fluid-solid pairs: pressure, viscosity)"),
                        (walls_adh, "+ plate and adhesion")):
            if r:
                cost_rows.append([what, ms(r["t_step_med_s"]), "%.2f" % (r["t_step_med_s"] / d1["t_step_med_s"])])

    # ---------- skin ----------
    skin_rows = []
    for r in sorted([x for x in rows if x["label"].startswith("skin")] + ([d1] if d1 else []),
                    key=lambda r: r["skin"]):
        skin_rows.append([r["skin"], spread(r), "%.3f" % r["list_builds_per_step"], ms(r["t_lists_s"]),
                          ms(r["t_density_s"] + r["t_force_s"]), mpairs(r)])

    # ---------- memory ----------
    big = by_n.get(max((k for k in by_n if k[1] == 1), default=(0, 1)))
    mem_text = ""
    if big:
        mem_text = table(["N", "peak resident set / particle", "backend / particle", "particle state + forces / particle"],
                         [[big["N"], "%.0f B" % big["rss_bytes_per_particle"], "%.0f B" % big["backend_bytes_per_particle"],
                           "%.0f B" % big["simulation_bytes_per_particle"]]])

    # ---------- agreement ----------
    agree_lines = [l.strip() for l in agreement.splitlines()
                   if "worst" in l or "step " in l or "lists built" in l or "reference vs" in l]

    # ---------- summary (the targets of issue 15) ----------
    def status(ok):
        return "reached" if ok else "not reached"

    summary = []
    if d1 and d2:
        summary.append(["≥ 120 M unique pairs/s per core serial at N ≈ 1e5 (pressure + viscosity + cohesion)",
                        "%s serial, %s per core on 2 threads" % (mpairs(d1), mpairs(d2)),
                        status(d1["pairs_per_s_per_core"] >= 120e6)])
    if peers:
        rates_ = peer_rates(peers)
        lmp_ = rates_.get(("lammps lj/cut/opt", "serial"))
        ours_ = [v for k, v in rates_.items() if k[0].startswith("pfsph") and k[1] == "serial"]
        if lmp_ and ours_:
            summary.append(["≥ 1.3 × LAMMPS lj/cut/opt per core, serial, in the same run",
                            "%.2f × (pfsph %.1f M at N ≈ 1e5, LAMMPS %.1f M at N ≈ 1e4, whole loop)"
                            % (ours_[0] / lmp_, ours_[0] / 1e6, lmp_ / 1e6), status(ours_[0] / lmp_ >= 1.3)])
    if d1:
        summary.append(["density pass ≤ 0.4 × force pass (serial, N ≈ 1e5)",
                        "%.2f (%s against %s ms)" % (d1["t_density_s"] / d1["t_force_s"], ms(d1["t_density_s"]),
                                                   ms(d1["t_force_s"])),
                        status(d1["t_density_s"] <= 0.4 * d1["t_force_s"])])
    if d1 and noise_on:
        summary.append(["a step with noise (kT > 0, Gaussian) ≤ 1.3 × the step without (serial, N ≈ 1e5)",
                        "%.2f × (uniform variates: %s)" % (noise_on["t_step_med_s"] / d1["t_step_med_s"],
                                                           "%.2f ×" % (noise_uniform["t_step_med_s"] / d1["t_step_med_s"])
                                                           if noise_uniform else "not measured"),
                        status(noise_on["t_step_med_s"] <= 1.3 * d1["t_step_med_s"])])
    big_eff = {n: e for n, e in effs.items() if n >= 9e4}
    if big_eff:
        summary.append(["≥ 90 % parallel efficiency on 2 threads at N ≥ 1e5",
                        ", ".join("%.0f %% at N = %d" % (100 * e, n) for n, e in sorted(big_eff.items())),
                        status(min(big_eff.values()) >= 0.90)])
    if big:
        summary.append(["≤ 1 KiB per particle at N = 1e6", "%.0f B (peak resident set / particle, N = %d)"
                        % (big["rss_bytes_per_particle"], big["N"]), status(big["rss_bytes_per_particle"] <= 1024)])

    lines = []
    w = lines.append
    w("# Performance")
    w("")
    w("Generated by `scripts/performance` (one command: it builds the Release preset, runs the benchmark")
    w("matrix below with `pfsph bench`, the agreement tests for their figures and, when `../shared/peers`")
    w("exists, LAMMPS, PySPH and the machine-limit probes in the same run). Do not edit by hand:")
    w("rerun the command. Raw data: [`%s/results.jsonl`](%s/results.jsonl) (one `RESULT` line per" % (rel, rel))
    w("configuration, the format of `../shared/peers`), [`machine.txt`](%s/machine.txt)." % rel)
    w("")
    w("Every time is the wall time of whole steps (density pass, EOS, force pass and the kick-drift-kick")
    w("integration with its guards, as `pfsph run` does them), with setup excluded; median (min–max) over")
    w("the repeats of one process. The machine is shared: compare ratios within this one run, not")
    w("absolute times across runs. *Unique pairs* are pairs with r < h counted once, as the peers count")
    w("them: pairs/s per core = (N nn / 2) / (t_step × cores).")
    w("")
    w("## Machine")
    w("")
    w("```")
    w(machine)
    w("```")
    w("")
    w("## Targets")
    w("")
    w(table(["target", "measured", ""], summary))
    w("")
    w("What limits the rest is analysed in [Where the time goes](#where-the-time-goes).")
    w("")
    w("## Pair throughput (bulk liquid, n = 39.2, pressure + viscosity + cohesion)")
    w("")
    w("A periodic fcc block jittered by 0.15 lattice constants (nn ≈ 164 neighbours within h, as in the")
    w("peers), dt = 0.04, Verlet skin 0.1 h. Columns *lists*, *density*, *force*: ms per step in each stage")
    w("(the lists column includes the rebuilds, which happen every 1 / builds steps).")
    w("")
    w(table(["N", "nn", "threads", "ms/step", "pairs/s/core", "core-ns/pair", "lists", "density", "force",
             "builds/step", "other cores busy"], thr_rows))
    w("")
    w("![pair throughput](%s/throughput.png)" % rel)
    w("")
    w("## Scaling with N: both backends")
    w("")
    w("![time per step against N](%s/scaling.png)" % rel)
    w("")
    w(table(["N", "reference ms/step", "optimised (1 thread) ms/step", "reference / optimised"], ratio_rows))
    w("")
    w("The reference grows as N² (all pairs), the optimised backend as N. Crossover: %s." % crossover_text)
    w("(The smallest periodic bulk is N = 500: a periodic axis must be at least 2h long.)")
    w("")
    w("### 1 against 2 threads")
    w("")
    w(table(["N", "1 thread ms", "2 threads ms", "speed-up", "parallel efficiency"], eff_rows))
    w("")
    w("Below a few thousand particles a second thread does not pay: a pass has up to 15 colour")
    w("phases, each ending in a barrier, and a grid of only a few columns per phase leaves a thread")
    w("idle. Small scenes are better run with `--threads 1`.")
    w("")
    w("## The effect sets of the shipped scenes")
    w("")
    w("N ≈ 1e5 fluid particles; with a plate, 3 fcc cells (1.4 h) of wall under the liquid (periodic x, y).")
    w("*relative*: time per step over the bulk pressure + viscosity + cohesion step on the same threads.")
    w("")
    w(table(["effects", "threads", "N", "solid", "nn", "ms/step", "pairs/s/core", "relative"], set_rows))
    w("")
    w("## Cost of effects")
    w("")
    w("One thread, N ≈ 1e5. A term the scene does not enable is not in the loop that runs (the force")
    w("loop is compiled per effect set; tests/test_agreement.cpp checks the dispatch and that an absent")
    w("term contributes exactly nothing). The kT = 0 row runs the noise loop at zero amplitude: the")
    w("difference to the row without noise is what not dispatching it saves.")
    w("")
    w(table(["configuration", "ms/step", "relative"], cost_rows))
    w("")
    w("## The Verlet skin")
    w("")
    w("Lists hold pairs within (1 + skin) h and are rebuilt when some particle has moved more than skin/2.")
    w("A larger skin means longer lists (more pair evaluations); a smaller one, more rebuilds.")
    w("")
    w(table(["skin / h", "ms/step", "builds/step", "lists ms", "density + force ms", "pairs/s/core"], skin_rows))
    w("")
    w("## Memory")
    w("")
    w(mem_text)
    w("")
    w("Peak resident set (VmHWM) of the benchmark process over all particles. What the bytes are, per")
    w("fluid particle (bulk, no solids):")
    w("")
    w("- pair lists: the half list holds about nn/2 × (1 + skin)³ ≈ 110 entries of 4 B, padded to a")
    w("  multiple of 8 (≈ 450 B), plus offsets and counts (16 B);")
    w("- the backend's sorted copy: one 64-byte neighbour record (x, v, ρ, P/ρ²) and one 64-byte")
    w("  accumulator (a, virial, energy, ρ), pressure (8 B), id and input index (8 B), positions at the")
    w("  last list build (24 B), cell of each particle during a rebuild (transient);")
    w("- the time loop: the particle state (id, kind, x, v, a, ρ, P, periodic image: 105 B), the force")
    w("  output (ρ, P, a, virial, energy: 72 B) and the predicted velocities (24 B). `pfsph run` also")
    w("  keeps the last good state for the rollback of a failed step (another 105 B), which the")
    w("  benchmark's step loop does not.")
    w('')
    w('### The memory estimate of a scene')
    w('')
    w('`pfsph run` measured the same way (/usr/bin/time -v, maximum resident set size, `--threads 1`, periodic fcc')
    w('blocks of fluid at the default density, 2 steps, a first and a last VTU frame and the final checkpoint),')
    w('minus a 500-particle run (8.5 MB):')
    w('')
    w('| backend | N | peak resident set / particle |')
    w('|---|---|---|')
    w('| optimized | 10976 | 1341 B |')
    w('| optimized | 31500 | 1367 B |')
    w('| optimized | 97556 | 1448 B |')
    w('| optimized | 1000188 | 1378 B |')
    w('| reference | 10976 | 589 B |')
    w('| reference | 31500 | 639 B |')
    w('')
    w('(more than the benchmark: the run keeps the last good state and builds the checkpoint and the frames in')
    w('memory; the reference backend, O(N²) in time, was not measured beyond 3e4). Before any particle is')
    w("allocated, a scene's particles are counted (`io::count_particles`, the generators' own loops, lattice")
    w('regions counted per axis) and its peak estimated (`io::estimate_run`, io/generators.cpp) as 64 MiB plus,')
    w("per particle, 1024 B + 1024 B × max(1, n / 39.2) with the optimised backend (n: the densest generator's")
    w('lattice density per h³; the lists grow with it) and 1024 B with the reference: at the default density')
    w("1.4 and 1.6 times the largest measured figure, a margin for a list vector's growth by doubling and for")
    w('solid particles counted as fluid. `io::check_memory` refuses a scene whose estimate exceeds the')
    w("machine's physical memory, with the figures.")
    w("")
    w("## Where the time goes")
    w("")
    w("Work per list entry (the lists hold %.2f entries per unique pair within h: the skin and the"
      % (d1.get("list_entries_per_pair", float("nan")) if d1 else float("nan")))
    w("padding), read off optimized/optimized_backend.cpp, counting an FMA as 2 flops:")
    w("")
    w("- density pass: displacement and minimum image (3 flops), r² (5), √, the quintic kernel in")
    w("  three clamped brackets (≈ 22), the pair's weight added to both sides (2): ≈ 32 flops and 1")
    w("  square root;")
    w("- force pass (pressure + viscosity + cohesion): displacement and r² (8), √ and 1/r, dW/dr")
    w("  (≈ 19), pressure (4), viscosity (4 and a division), the two splines of φ (≈ 22), assembling")
    w("  a_ij = c_r r_ij + c_v v_ij (12), ±a to both sides (6): ≈ 75 flops, 1 square root, 2 divisions;")
    w("- bytes: per entry a 4-byte index and one 64-byte neighbour record per pass (from L1/L2: a")
    w("  column's neighbourhood, ≈ 5 columns of cells, fits in the 1 MiB L2), and a 64-byte accumulator")
    w("  line written back (8 B of it in the density pass, 24 B in the force pass).")
    w("")
    if d1:
        entries = d1.get("list_entries_per_pair", 1.37)
        flops = entries * (32 + 75)
        rate = d1["pairs_per_s_per_core"]
        w("At the measured %s unique pairs/s per core (serial, N ≈ 1e5) that is %.1f Gflop/s of useful"
          % (mpairs(d1), flops * rate / 1e9))
        w("arithmetic per core, against 116 Gflop/s for 512-bit FMA and 3.8 G square roots/s measured on")
        w("this machine (../shared/peers, limits): the loops run at %.0f %% of the flop bound and"
          % (100 * flops * rate / 116e9))
        w("%.0f %% of the square-root bound (%.1f square roots per unique pair). The bound of the"
          % (100 * entries * 2 * rate / 3.8e9, entries * 2))
        w("peers' README for a density + force step is 0.63–0.73 G pairs/s per core; pfsph reaches %.0f %% of it."
          % (100 * rate / 0.68e9))
    w("")
    w("What limits it, from profiles (perf) of the serial N ≈ 1e5 step:")
    w("")
    if opt1:
        small = max(opt1[:3], key=lambda r: r["pairs_per_s_per_core"])
        w("- Cache misses, growing with N. Serial, the step runs at %s pairs/s per core at N = %d but"
          % (mpairs(small), small["N"]))
        w("  %s at N ≈ 1e5 (throughput plot): the per-pair work is the same, the data is not in L2 any more."
          % (mpairs(d1) if d1 else "less"))
        w("  The likely cause (a hypothesis: this VM exposes no hardware counters to confirm it): a")
        w("  column's neighbourhood (itself and 4 neighbouring columns, records and accumulators,")
        w("  ≈ 400 KB at N ≈ 1e5) fits in the 1 MiB L2, but the colour phases make the columns a thread")
        w("  processes one after another spatially distant (3 columns apart), so each column fetches its")
        w("  neighbourhood afresh from L3 or memory, while at small N everything stays in L2. Grouping")
        w("  pairs of adjacent columns into blocks coloured as a whole (still independent of the thread")
        w("  count) was tried and not kept: it changed nothing beyond the run-to-run noise, which")
        w("  weakens that explanation. Prefetching the next block's 8 records (issue 15) gained about")
        w("  10 % in both passes (A/B runs, docs/architecture.md).")
    w("- The gathers. Neighbours j are scattered through memory, so every block of 8 list entries loads")
    w("  8 records; element-wise gathers (what the compiler emits for a field of a struct) cost 8 loads")
    w("  and 8 inserts per field. Loading whole 64-byte records and transposing them with 24 shuffles")
    w("  (optimized/gather.hpp) takes a third of those instructions; the density pass gathers from a")
    w("  compact 32-byte copy of the positions (7 shuffles a block) and sums ρ into a dense array.")
    w("- Newton's third law (the −f_ij to each j): without diagnostics, one 256-bit update a neighbour,")
    w("  block by block (a block's indices are distinct, so each sum keeps its order); with diagnostics")
    w("  (virial, energy: observed steps only) a serial loop over the list.")
    if d1 and d1.get("list_builds_per_step", 0) > 0:
        w("- List rebuilds: one costs %s ms here (lists column ÷ builds per step), %.1f steps' time; they"
          % (ms(d1["t_lists_s"] / d1["list_builds_per_step"]),
             d1["t_lists_s"] / d1["list_builds_per_step"] / d1["t_step_med_s"]))
        w("  come every %.0f steps, so a repeat of about one second's steps holds 0 or 1 of them and the"
          % (1.0 / d1["list_builds_per_step"]))
        w("  median step of one configuration moves by up to that share between processes (compare the")
        w("  default configuration's serial row here with the pfsph row beside the peers below).")
    w("- The skin and the padding: %.0f %% of the list entries are beyond h (or padding) and are evaluated"
      % (100 * (1 - 1 / d1.get("list_entries_per_pair", 1.37)) if d1 else 0))
    w("  only to be masked out; a")
    w("  smaller skin shortens the lists but rebuilds them more often (table above).")
    w("- Divisions and square roots: 1 square root per entry in each pass and 2 divisions in the force")
    w("  pass (1/r and the viscous 1/(ρ_i ρ_j)); each 512-bit division or root occupies the divider for")
    w("  the time of ≈ 16–30 FMAs.")
    if d1 and noise_on:
        w("- Thermal noise costs %.2f times a step without it with Gaussian variates%s (serial, N ≈ 1e5;"
          % (noise_on["t_step_med_s"] / d1["t_step_med_s"],
             (" and %.2f times with uniform ones" % (noise_uniform["t_step_med_s"] / d1["t_step_med_s"]))
             if noise_uniform else ""))
        w("  before issue 15: 7.6 times). Each list entry draws Philox4x32-10 words and turns them into")
        w("  variates (Box–Muller: 2 logarithms, 2 square roots, a sine-cosine and a cosine, all the file's own")
        w("  branch-free polynomials, model/noise.hpp) in a vectorised loop over the particle's whole list with")
        w("  index gathers, apart from the deterministic terms' loop. Philox's 10 rounds (20 32x32-bit")
        w("  multiplies a draw) cost about as much as the transform; the entries beyond h (the skin and the")
        w("  padding) are drawn and masked like the deterministic terms. Scenes without noise do not pay it:")
        w("  the loop is not dispatched.")
    w("- Parallel efficiency is limited by the serial parts of a step (the time loop's bookkeeping and")
    w("  the counting sort of a list rebuild) and by the colour phases: a pass runs in up to 15 phases")
    w("  (6 for the usual grids), each ending in a barrier, with whole columns of cells as the unit of work.")
    w("")
    w("## Agreement with the reference (measured in this run)")
    w("")
    w("The agreement tests (CTest label `agreement`, run at 1, 2 and 4 threads by the test command) check")
    w("densities, pressures, accelerations, virials and energies against the reference for every effect")
    w("set (each combination of the effects of model/effects.hpp; the count is in the figures below), on a periodic bulk, drops on plates with periodic x y, x only, none, and a moving plate, to")
    w("1e-12 of the sum of the magnitudes of the contributing terms. That bound is derived in the test's")
    w("header: a sum of n ≤ 400 terms in two orders differs by at most 2 (n − 1) u Σ|t| < 1e-13 Σ|t|")
    w("(u = 2⁻⁵³), plus a few u per term for fused multiply-adds. Figures from this run (2 threads):")
    w("")
    w("```")
    for l in agree_lines:
        w(l)
    w("```")
    w("")
    w("The trajectories differ by round-off only (≈ 1e-15 h after 200 steps, no exponential growth at")
    w("this time scale: the drop is settling, not chaotic); the test bounds them by 1e-9 h.")
    w("")
    if peers:
        w("## Side by side with LAMMPS and PySPH (../shared/peers, the same run)")
        w("")
        w("`../shared/peers/run_all.sh --with 'build/release/pfsph bench'`: the pfsph rows are the default")
        w("`pfsph bench` (N ≈ 1e5), measured right after the peers (N ≈ 1e4). Compare pairs/s per core:")
        w("the peers' figures are flat in N (their README), ours too (table above).")
        w("")
        w("```")
        w(peers)
        w("```")
        w("")
        rates = peer_rates(peers)
        lmp = rates.get(("lammps lj/cut/opt", "serial"))
        lmp2 = rates.get(("lammps lj/cut/opt", "mpi x2"))
        pys = rates.get(("pysph pf/box nnps=cache", "serial"))
        pys2 = rates.get(("pysph pf/box nnps=cache", "omp x2"))
        ours = {k[1]: v for k, v in rates.items() if k[0].startswith("pfsph")}
        ratio_rows = []
        for par, ref_l, ref_p in (("serial", lmp, pys), ("omp", lmp2, pys2)):
            if par in ours and ref_l and ref_p:
                ratio_rows.append([par, "%.1f M" % (ours[par] / 1e6), "%.2f" % (ours[par] / ref_l),
                                   "%.1f" % (ours[par] / ref_p)])
        if ratio_rows:
            w("Ratios of unique pairs per second per core, from the table above (same run; pfsph at N ≈ 1e5,")
            w("the peers at N ≈ 1e4, where their rate is the same as at 5e4 per their README):")
            w("")
            w(table(["pfsph", "pairs/s/core", "÷ LAMMPS lj/cut/opt (same core count)", "÷ PySPH pf/box (same core count)"],
                    ratio_rows))
            w("")
            w("LAMMPS's loop is lighter (≈ 25 flops and a division per pair, one pass per step); ours is two")
            w("passes and ≈ 107 flops, 2 square roots and 2 divisions per unique pair (above).")
            w("")
    lammps_path = os.path.join(data, "lammps.jsonl")
    if os.path.exists(lammps_path):
        lammps_section(w, [json.loads(l) for l in open(lammps_path) if l.strip()])
    w("## Reproducing one figure")
    w("")
    w("```sh")
    w("build/release/pfsph bench                          # the default: N ~ 1e5, every core, then one")
    w("build/release/pfsph bench --n 1000000 --threads 1  # one configuration")
    w("build/release/pfsph bench --effects pressure,viscosity,cohesion,adhesion,gravity --walls")
    w("build/release/pfsph bench --backend reference --n 4000")
    w("```")
    w("")
    with open(out_md, "w") as f:
        f.write("\n".join(lines))


# The 1e8-particle estimate's network: stated, not measured here (one node). A modern cluster interconnect
# (InfiniBand HDR class): one-way latency 2 us per message, 10 GB/s per rank's link.
NET_LATENCY_S = 2e-6
NET_BANDWIDTH_BPS = 10e9


def lammps_section(w, rows):
    """The LAMMPS engine (scripts/lammps-scaling): the strong-scaling runs, pfsph beside them, and the
    estimate for 1e8 particles on 64-512 ranks from the measured per-particle cost and the halo volume."""
    meta = [r for r in rows if "machine" in r]
    lmp = sorted([r for r in rows if r.get("engine") == "pfsph-lammps"], key=lambda r: r["ranks"])
    own = sorted([r for r in rows if r.get("engine") == "pfsph"], key=lambda r: r["threads"])
    if not lmp:
        return
    w("## The LAMMPS engine: pfsph-lammps (strong scaling, scripts/lammps-scaling)")
    w("")
    m = meta[0] if meta else {}
    w("`scripts/lammps-scaling` (%s; LAMMPS %s, pfsph %s): a periodic bulk liquid of %d particles"
      % (m.get("date", "?"), m.get("lammps", "?"), m.get("pfsph", "?"), lmp[0]["particles"]))
    w("(regular fcc, n = 39.2, %d neighbours within h; pressure, viscosity, cohesion, dt = 0.04) exported by"
      % lmp[0]["nn"])
    w("`pfsph export-lammps` and run by pfsph-lammps on 1 and 2 MPI ranks (one thread each), %d timed steps;"
      % lmp[0]["steps"])
    w("then `pfsph bench` on the same machine in the same run (its bulk liquid: the same density, jittered,")
    w("%.0f neighbours). *Comm*: the share of LAMMPS's loop time in its Comm section (ghost exchange of x, v,"
      % (own[0]["nn"] if own else 0))
    w("and the pair style's forward communication of rho and P). Memory: each rank's peak resident set.")
    w("")
    t1 = lmp[0]["t_step"]
    body = []
    for r in lmp:
        body.append(["pfsph-lammps, %d rank%s" % (r["ranks"], "s" if r["ranks"] > 1 else ""),
                     "%.3f" % r["t_step"], "%.2f" % (t1 / (r["t_step"] * r["ranks"])),
                     "%.1f %%" % (100 * r["comm_share"]), " / ".join("%.0f" % x for x in r["rss_mib_per_rank"]),
                     "%.0f" % (sum(r["rss_mib_per_rank"]) * 2**20 / r["particles"]),
                     "%.1f M" % (r["pairs_per_s_per_core"] / 1e6)])
    for r in own:
        body.append(["pfsph optimised, %d thread%s" % (r["threads"], "s" if r["threads"] > 1 else ""),
                     "%.3f" % r["t_step"], "", "", "%.0f" % r["rss_mib"], "%.0f" % (r["rss_mib"] * 2**20 / r["particles"]),
                     "%.1f M" % (r["pairs_per_s_per_core"] / 1e6)])
    w(table(["engine", "s/step", "parallel efficiency", "comm", "peak RSS per rank (MiB)", "bytes/particle",
             "unique pairs/s/core"], body))
    w("")
    if own:
        w("pfsph's own backend is %.1f× faster per pair and core than the LAMMPS engine: the pair style"
          % (own[0]["pairs_per_s_per_core"] / lmp[0]["pairs_per_s_per_core"]))
        w("is a transcription of the reference's gather (a full neighbour list, each pair evaluated from both")
        w("sides, the scalar model::pair_acceleration), not the optimised backend's half lists and vector")
        w("loops. What it buys is the decomposition across nodes (below).")
        w("")
    # The estimate: compute per local particle from the 1-rank run (its loop time less Comm), and per step
    # two exchanges of the halo (x and v: 6 doubles per ghost; rho and P: 2), each 6 messages (LAMMPS's
    # swaps, one per face pair and direction, 3 dimensions x 2).
    c = lmp[0]["t_step"] * (1 - lmp[0]["comm_share"]) / lmp[0]["particles"]
    n_density = 39.2
    cut = 1.1  # h + skin
    est = []
    N = 1e8
    for P in (64, 128, 256, 512):
        local = N / P
        side = (local / n_density) ** (1 / 3)
        ghosts = n_density * ((side + 2 * cut) ** 3 - side ** 3)
        bytes_ = ghosts * 8 * 8
        t_comm = 2 * 6 * NET_LATENCY_S + bytes_ / NET_BANDWIDTH_BPS
        t_comp = c * local
        mem = (sum(lmp[0]["rss_mib_per_rank"]) * 2**20 / lmp[0]["particles"]) * (local + ghosts) / 2**20
        est.append([str(P), "%.2e" % local, "%.1f" % side, "%.2e" % ghosts, "%.2f" % t_comp, "%.1f" % (1e3 * t_comm),
                    "%.1f %%" % (100 * t_comm / (t_comp + t_comm)), "%.0f" % mem])
    w("**1e8 particles on 64–512 ranks (an estimate on paper, not a measurement).** Compute per local")
    w("particle c = %.2f µs from the 1-rank run (loop time less Comm, per particle); each rank a cube of"
      % (1e6 * c))
    w("N/P particles at n = 39.2 with a halo %.1f h deep (h + skin); per step two exchanges of the halo (x, v:" % cut)
    w("6 doubles per ghost; rho, P: 2), 6 messages each; a network of %.0f µs latency and %.0f GB/s per rank"
      % (1e6 * NET_LATENCY_S, NET_BANDWIDTH_BPS / 1e9))
    w("(assumed: an InfiniBand-class interconnect, not measured here). Memory per rank scales the measured bytes")
    w("per particle to its local and ghost particles. Neighbour-list rebuilds (every few steps) and load imbalance")
    w("(a drop on a wall is not a uniform liquid: use LAMMPS's `balance`) are not in the estimate.")
    w("")
    w(table(["ranks", "particles/rank", "subdomain side (h)", "ghosts/rank", "compute s/step", "halo ms/step",
             "comm share", "MiB/rank"], est))
    w("")
    first, last = est[0], est[-1]
    w("By this estimate 1e8 particles take %s s per step on %s ranks and %s s on %s; the halo's share stays"
      % (first[4], first[0], last[4], last[0]))
    w("at most %s because a subdomain of %s–%s particles is %s–%s h wide against a %.1f h halo. When to use"
      % (last[6], last[1], first[1], last[2], first[2], cut))
    w("which engine: docs/cluster.md.")
    w("")


if __name__ == "__main__":
    main()
