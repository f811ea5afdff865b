"""Catch test names as ctest sees them (tests/CMakeLists.txt registers each
TEST_CASE as "LABEL.FILE: NAME" through catch_discover_tests):
  - no ';' '[' ']': CMake reads the discovered names as a list, so ';' cut a
    name in two and an unmatched '[' glued the next names onto it (one
    ctest "test" of 313 characters); either way the ctest entry ran a filter
    that matched no test case, and the test itself never ran;
  - at most MAX characters, so that ctest's lines stay readable.
Args: source dir, build dir."""
import glob
import os
import re
import sys

MAX = 140
src = sys.argv[1]
bad = []
name_re = re.compile(r'TEST_CASE\(\s*((?:"(?:[^"\\]|\\.)*"\s*)+)', re.S)
for path in sorted(glob.glob(os.path.join(src, "tests", "*", "*.cpp"))):
    label = os.path.basename(os.path.dirname(path))
    stem = os.path.splitext(os.path.basename(path))[0]
    text = open(path, encoding="utf-8").read()
    for m in name_re.finditer(text):
        name = "".join(re.findall(r'"((?:[^"\\]|\\.)*)"', m.group(1)))
        full = f"{label}.{stem}: {name}"
        where = f"{os.path.relpath(path, src)}:{text.count(chr(10), 0, m.start()) + 1}"
        for ch in ";[]":
            if ch in name:
                bad.append(f"{where}: '{ch}' in test name: {name}")
        if len(full) > MAX:
            bad.append(f"{where}: ctest name of {len(full)} characters (at most {MAX}): {full}")
for b in bad:
    print("FAIL:", b, file=sys.stderr)
sys.exit(1 if bad else 0)
