#!/usr/bin/env python3
"""Every repository path a Markdown page names must exist (docs/model.md's "where each term lives").

  check_doc_paths.py ROOT PAGE...   exit 1 listing each named path that does not exist under ROOT
  check_doc_paths.py --self-test    shows the check fails on a missing path and passes on present ones

A path is a word that starts with one of the repository's top-level folders and a slash (model/eos.hpp,
core/simulation.cpp, frames/*.vtu is not one: frames/ is no folder of the repository); a * in it must
match at least one file. Folders git ignores (build/, output/) are not the repository's: what a build
has made depends on which targets it built (the quick tier builds no pfsph-lammps), so a page naming
build/release/pfsph-lammps is not checked against the build tree.
"""
import glob
import os
import re
import subprocess
import sys
import tempfile


def ignored_by_git(root, d):
    """True when ROOT is a git checkout that ignores its folder D."""
    try:
        r = subprocess.run(["git", "-C", root, "check-ignore", "-q", d + "/"], capture_output=True)
    except OSError:
        return False
    return r.returncode == 0


def named_paths(text, root):
    tops = sorted(d for d in os.listdir(root)
                  if os.path.isdir(os.path.join(root, d)) and not d.startswith(".") and not ignored_by_git(root, d))
    word = re.compile(r"(?<![\w./-])((?:%s)/[\w./*-]*[\w*])" % "|".join(re.escape(t) for t in tops))
    return sorted(set(m.group(1) for m in word.finditer(text)))


def missing(root, page):
    with open(page, encoding="utf-8") as f:
        text = f.read()
    out = []
    for p in named_paths(text, root):
        full = os.path.join(root, p)
        ok = glob.glob(full) if "*" in p else os.path.exists(full)
        if not ok:
            out.append(p)
    return out


def self_test():
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "model"))
        open(os.path.join(root, "model", "eos.hpp"), "w").close()
        page = os.path.join(root, "page.md")
        with open(page, "w") as f:
            f.write("| eq. 5 | EOS | model/eos.hpp `Eos::pressure`; model/gone.cpp `x`; model/*.hpp |\n")
        got = missing(root, page)
        if got != ["model/gone.cpp"]:
            print("self-test: expected only model/gone.cpp missing, got", got)
            return 1
        with open(page, "w") as f:
            f.write("model/eos.hpp and model/*.hpp, not a path: sub/eos.hpp\n")
        got = missing(root, page)
        if got:
            print("self-test: expected nothing missing, got", got)
            return 1
        # a folder git ignores is not the repository's: its paths are not checked; a tracked one's are
        subprocess.run(["git", "-C", root, "init", "-q"], check=True)
        with open(os.path.join(root, ".gitignore"), "w") as f:
            f.write("/build/\n")
        os.makedirs(os.path.join(root, "build"))
        with open(page, "w") as f:
            f.write("build/release/pfsph-lammps and model/gone.hpp\n")
        got = missing(root, page)
        if got != ["model/gone.hpp"]:
            print("self-test: expected only model/gone.hpp missing (build/ is ignored), got", got)
            return 1
    print("self-test: the check fails on a missing path and passes on present ones")
    return 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) < 3:
        print(__doc__)
        return 2
    root, bad = argv[1], 0
    for page in argv[2:]:
        for p in missing(root, page):
            print(f"{page}: names {p}, which does not exist")
            bad += 1
    if bad == 0:
        print("every path named in", ", ".join(argv[2:]), "exists")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
