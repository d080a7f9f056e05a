#!/usr/bin/python3
"""tools/check_layering.py fails on what it must refuse and passes a clean tree (CTest test_layering, unit).

    /usr/bin/python3 tests/test_layering.py SOURCE_DIR

Each case writes a small tree of C++ files into a temporary folder, runs the check on it and
compares the exit code (and the offending file:line it names) with the expected verdict; the first
case is today's upward include that issue 14 removed (a suite including app/backend_factory.hpp).
"""
import os
import subprocess
import sys
import tempfile

SCRIPT = os.path.join(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."),
                      "tools", "check_layering.py")

CLEAN = {
    "model/pair.hpp": "#pragma once\n",
    "core/simulation.hpp": '#pragma once\n#include "model/pair.hpp"\n',
    "io/scene.cpp": '#include "core/simulation.hpp"\n#include "pfsph_version.hpp"\n',
    "runs/run.cpp": '#include "io/scene.cpp"\n#include "runs/backend_factory.hpp"\n',
    "runs/backend_factory.hpp": "#pragma once\n",
    "verification/runner.cpp": '#include "runs/backend_factory.hpp"\n#include <vector>\n',
    "app/main.cpp": '#include "verification/runner.cpp"\n// #include "tests/helpers.hpp" in a comment\n',
    "tests/test_x.cpp": '#include "app/main.cpp"\n#include "model/pair.hpp"\n',
    "docs/notes.txt": 'not C++: #include "app/main.cpp"\n',
}

CASES = [
    # (name, files added to the clean tree, expected exit code, text the output must contain)
    ("a suite includes the program's folder (issue 14's upward include)",
     {"verification/runner.cpp": '#include <vector>\n#include "app/backend_factory.hpp"\n'}, 1,
     'verification/runner.cpp:2: #include "app/backend_factory.hpp" runs upward'),
    ("core includes io", {"core/observables.cpp": '  #  include "io/scene.hpp"\n'}, 1,
     "core/observables.cpp:1:"),
    ("a backend includes its sibling", {"optimized/b.cpp": '#include "reference/r.hpp"\n'}, 1,
     "a sibling of the same layer"),
    ("a folder with sources and no layer", {"newsuite/case.cpp": '#include "runs/run.hpp"\n'}, 1,
     "newsuite/: C++ sources in a folder without a layer"),
    ("an include of a folder with no layer", {"io/x.cpp": '#include "elsewhere/y.hpp"\n'}, 1,
     "folder elsewhere/ has no layer"),
    ("a bare include that is neither generated nor beside the file", {"io/x.cpp": '#include "missing.hpp"\n'}, 1,
     'io/x.cpp:1: #include "missing.hpp" names no folder'),
    ("a bare include beside the file", {"io/x.cpp": '#include "y.hpp"\n', "io/y.hpp": "#pragma once\n"}, 0,
     "runs downward"),
    ("the docs' folder table disagrees",
     {"docs/architecture.md": "| folder | layer | holds | may include |\n|---|---|---|---|\n| `model/` | 5 | x | y |\n"},
     1, "model/ has layer '5'"),
    ("the clean tree", {}, 0, "runs downward"),
]


def run_case(files):
    with tempfile.TemporaryDirectory(prefix="pfsph-layering-") as root:
        tree = dict(CLEAN)
        tree.update(files)
        for rel, text in tree.items():
            os.makedirs(os.path.join(root, os.path.dirname(rel)), exist_ok=True)
            with open(os.path.join(root, rel), "w") as f:
                f.write(text)
        p = subprocess.run([sys.executable, SCRIPT, root], capture_output=True, text=True)
        return p.returncode, p.stdout + p.stderr


failed = 0
for name, files, want_rc, want_text in CASES:
    rc, out = run_case(files)
    ok = rc == want_rc and want_text in out
    failed += not ok
    print(f"{'ok  ' if ok else 'FAIL'} {name}: exit {rc} (want {want_rc})" + ("" if ok else f"\n{out}"))
sys.exit(1 if failed else 0)
