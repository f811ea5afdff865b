#!/usr/bin/env python3
"""Includes point down: every `#include "..."` in the source tree names a file
in its own layer or in a layer it is allowed to use (README.md "Layout" draws
the same edges). A file's layer is the longest folder of LAYERS that holds it;
a file in no layer, or an include of a file in no layer, fails too, so a new
folder must be placed here before it is used.

    tests/unit/include_layers.py SOURCE_DIR [BUILD_DIR]

First it checks itself on a temporary tree with one include that points up
and one that points sideways (both must be reported), then the real tree.
"""
import os
import re
import subprocess
import sys
import tempfile

# layer -> the layers its files may include (a layer may always include itself).
# Bottom up: common -> geometry -> engine, analysis -> io -> run -> process;
# net under both process and scheduler; benchmarks, the test oracles and the
# tests on top.
WORKER_LIBS = ["worker/geometry", "worker/engine", "worker/analysis", "worker/io", "worker/run"]
LAYERS = {
    "common": [],
    "worker/geometry": ["common"],
    "worker/engine": ["common", "worker/geometry"],
    # apart from integration: the analysis reads configurations, never the engine
    "worker/analysis": ["common", "worker/geometry"],
    "worker/io": ["common", "worker/geometry", "worker/analysis"],
    "worker/run": ["common", "worker/geometry", "worker/engine", "worker/analysis", "worker/io"],
    "net": ["common"],
    "worker/process": ["common", "net"] + WORKER_LIBS,
    "worker": ["common", "net", "worker/process"] + WORKER_LIBS,  # worker/main.cpp
    "worker/bench": ["common", "worker/process"] + WORKER_LIBS,   # never scheduler/
    "scheduler": ["common", "net"],
    # the dispatch and warm-start benchmarks drive real workers in-process
    "scheduler/bench": ["common", "net", "scheduler", "worker/process", "worker/bench"] + WORKER_LIBS,
    # the all-pairs oracles: a test library on the engine's State and the
    # analysis' types; no production folder may include it
    "tests/oracles": ["common", "worker/geometry", "worker/engine", "worker/analysis"],
    "tests": ["common", "net", "scheduler", "worker", "worker/process", "worker/bench",
              "tests/oracles"] + WORKER_LIBS,
}

# (including file, included folder): edges that break the layering today, each
# with the reason it is still there.
EXCEPTIONS = set()

SOURCE_SUFFIXES = (".h", ".hpp", ".cpp", ".cc", ".inc", ".in")
SKIP_DIRS = {".git", "build", "docs", "schemas", "examples", "deploy"}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def layer_of(path):
    best = None
    for layer in LAYERS:
        if path == layer or path.startswith(layer + "/"):
            if best is None or len(layer) > len(best):
                best = layer
    return best


def source_files(root):
    try:
        out = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard"], cwd=root,
                             capture_output=True, text=True, check=True).stdout.split("\n")
        files = [f for f in out if f]
    except (subprocess.CalledProcessError, FileNotFoundError):
        files = []
        for d, dirs, names in os.walk(root):
            dirs[:] = [x for x in dirs if x not in SKIP_DIRS]
            files += [os.path.relpath(os.path.join(d, n), root) for n in names]
    return sorted(f for f in files if f.endswith(SOURCE_SUFFIXES) and f.split("/")[0] not in SKIP_DIRS
                  and os.path.isfile(os.path.join(root, f)))


def resolve(root, including, name):
    """The repository path an include names: relative to the root (the
    project's convention), else to the including file's folder, else None
    (a generated header such as build_info.h)."""
    if os.path.isfile(os.path.join(root, name)):
        return os.path.normpath(name)
    here = os.path.normpath(os.path.join(os.path.dirname(including), name))
    if os.path.isfile(os.path.join(root, here)):
        return here
    return None


def problems(root):
    found = []
    for f in source_files(root):
        mine = layer_of(f)
        with open(os.path.join(root, f), encoding="utf-8", errors="replace") as fh:
            lines = fh.read().split("\n")
        if mine is None:
            found.append(f"{f}: in no layer (place its folder in tests/unit/include_layers.py)")
            continue
        for n, line in enumerate(lines, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = resolve(root, f, m.group(1))
            if target is None:
                continue
            theirs = layer_of(target)
            if theirs is None:
                found.append(f"{f}:{n}: includes {m.group(1)}, which is in no layer")
            elif theirs != mine and theirs not in LAYERS[mine] and (f, theirs) not in EXCEPTIONS:
                found.append(f"{f}:{n}: {mine} may not include {theirs} ({m.group(1)}); "
                             f"{mine} may use: {', '.join(LAYERS[mine]) or 'nothing else'}")
    return found


def self_test():
    """A tree with a clean include, one pointing up and one sideways: the check
    must report exactly the two bad ones."""
    tree = {
        "common/a.h": '#pragma once\n',
        "worker/geometry/box.h": '#pragma once\n#include "common/a.h"\n',
        "worker/engine/sim.h": '#pragma once\n#include "worker/geometry/box.h"\n',
        "worker/analysis/up.h": '#pragma once\n#include "worker/engine/sim.h"\n',      # sideways
        "worker/geometry/bad.h": '#pragma once\n#include "worker/run/r.h"\n',         # up
        "worker/run/r.h": '#pragma once\n#include "worker/engine/sim.h"\n',
    }
    with tempfile.TemporaryDirectory() as d:
        for path, text in tree.items():
            os.makedirs(os.path.join(d, os.path.dirname(path)), exist_ok=True)
            with open(os.path.join(d, path), "w") as fh:
                fh.write(text)
        got = problems(d)
    want = ["worker/analysis/up.h:2: worker/analysis may not include worker/engine",
            "worker/geometry/bad.h:2: worker/geometry may not include worker/run"]
    ok = len(got) == len(want) and all(g.startswith(w) for g, w in zip(got, want))
    if not ok:
        print("include_layers: self-test failed; expected\n  " + "\n  ".join(want) + "\ngot\n  " +
              "\n  ".join(got), file=sys.stderr)
    return ok


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else ".")
    if not self_test():
        return 1
    found = problems(root)
    if found:
        print("include_layers: includes that point up or sideways (README.md \"Layout\"):", file=sys.stderr)
        for p in found:
            print("  " + p, file=sys.stderr)
        return 1
    print(f"include_layers: {len(source_files(root))} files, every include points down")
    return 0


if __name__ == "__main__":
    sys.exit(main())
