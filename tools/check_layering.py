#!/usr/bin/python3
"""The layering of the project's C++ folders, written once, and the check that no include runs upward.

    /usr/bin/python3 tools/check_layering.py [ROOT]      (ROOT: the source tree, default: this script's ../)

Reads every #include "..." line of every C++ source (.cpp, .hpp, .h) in the folders of LAYERS and
fails (exit 1, one line per offence: file:line: what) when a file includes a header of a folder
whose layer is not below its own. A folder may include itself and any folder of a lower layer;
folders of one layer are siblings and include none of each other. An include without a folder
names a header the build generates (GENERATED) or one beside the including file. A folder with C++
sources that is not in LAYERS fails too, so a new folder must be given its layer here (one line).

When ROOT/docs/architecture.md exists, its folder table must give every folder of LAYERS the same
layer (the "layer" column), so the page and this table cannot drift apart. CTest runs this as
`layering` (label unit); tests/test_layering.py shows that it fails on an upward include.
"""
import os
import re
import sys

# folder -> layer. Lower layers never include higher ones. Gaps leave room: a new folder is one line.
LAYERS = {
    "model": 0,  # the physics, once
    "core": 10,  # state, backend interface, time loop, observables
    "reference": 20,  # the backends and the files
    "optimized": 20,
    "io": 20,
    "runs": 30,  # the backend factory and the one way to assemble a run
    "suite": 35,  # what every suite of gated cases shares: driver, checks, runner, statistics, SceneText
    "bench": 40,  # the first suites and the benchmarks
    "verification": 40,
    "manufactured": 50,  # suites on the shared driver
    "hardcases": 50,
    "studies": 60,  # what uses the suites, and the other front ends of the library
    "sliding": 60,
    "lammps": 60,
    "fuzz": 70,  # the fuzz targets: the readers of io/ and of the front ends (sliding/, lammps/)
    "app": 90,  # the program
    "tests": 100,  # the tests may include everything
}

# headers written by the build (CMakeLists.txt: cmake/version.cmake, cmake/calibration.hpp.in)
GENERATED = {"pfsph_version.hpp", "pfsph_calibration.hpp"}

SOURCE_SUFFIXES = (".cpp", ".hpp", ".h")
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')
DOC_ROW = re.compile(r"^\|\s*`([A-Za-z0-9_\-]+)/`\s*\|")


def sources(root, folder):
    for dirpath, dirnames, filenames in os.walk(os.path.join(root, folder)):
        dirnames[:] = sorted(d for d in dirnames if not d.startswith("."))
        for f in sorted(filenames):
            if f.endswith(SOURCE_SUFFIXES):
                yield os.path.join(dirpath, f)


def check_includes(root):
    problems = []
    for top in sorted(os.listdir(root)):
        if top.startswith((".", "build")) or not os.path.isdir(os.path.join(root, top)):
            continue
        files = list(sources(root, top))
        if top not in LAYERS:
            if files:
                problems.append(f"{top}/: C++ sources in a folder without a layer; give it one in LAYERS "
                                "(tools/check_layering.py)")
            continue
        for path in files:
            rel = os.path.relpath(path, root)
            with open(path, encoding="utf-8", errors="replace") as f:
                for n, line in enumerate(f, 1):
                    m = INCLUDE.match(line)
                    if not m:
                        continue
                    target = m.group(1)
                    if "/" not in target:
                        if target in GENERATED or os.path.exists(os.path.join(os.path.dirname(path), target)):
                            continue
                        problems.append(f"{rel}:{n}: #include \"{target}\" names no folder (and is neither "
                                        f"generated nor beside the file)")
                        continue
                    dest = target.split("/", 1)[0]
                    if dest == top:
                        continue
                    if dest not in LAYERS:
                        problems.append(f"{rel}:{n}: #include \"{target}\": folder {dest}/ has no layer")
                    elif LAYERS[dest] >= LAYERS[top]:
                        how = "a sibling of the same layer" if LAYERS[dest] == LAYERS[top] else "a higher layer"
                        problems.append(f"{rel}:{n}: #include \"{target}\" runs upward: {top}/ (layer "
                                        f"{LAYERS[top]}) includes {dest}/ ({how}, layer {LAYERS[dest]})")
    return problems


def check_doc(root):
    doc = os.path.join(root, "docs", "architecture.md")
    if not os.path.exists(doc):
        return []
    problems, seen, layer_col = [], {}, None
    with open(doc, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if line.startswith("| folder |"):
                layer_col = cells.index("layer") if "layer" in cells else None
                if layer_col is None:
                    problems.append(f"docs/architecture.md:{n}: the folder table has no 'layer' column")
                continue
            m = DOC_ROW.match(line)
            if m and layer_col is not None and len(cells) > layer_col:
                seen[m.group(1)] = (n, cells[layer_col])
    for folder, layer in LAYERS.items():
        if folder not in seen:
            problems.append(f"docs/architecture.md: the folder table has no row for {folder}/ (layer {layer})")
        elif seen[folder][1] != str(layer):
            problems.append(f"docs/architecture.md:{seen[folder][0]}: {folder}/ has layer '{seen[folder][1]}', "
                            f"tools/check_layering.py says {layer}")
    for folder, (n, value) in seen.items():
        if folder not in LAYERS and value not in ("", "—", "-"):
            problems.append(f"docs/architecture.md:{n}: {folder}/ has layer {value} but no entry in LAYERS")
    return problems


def main(argv):
    root = os.path.abspath(argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
    problems = check_includes(root) + check_doc(root)
    for p in problems:
        print(p)
    if problems:
        print(f"layering: {len(problems)} problem(s) (layers in tools/check_layering.py, docs/architecture.md)")
        return 1
    print(f"layering: every #include of {root} runs downward or within its folder")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
