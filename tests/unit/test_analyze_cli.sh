#!/usr/bin/env bash
# rheosweep-worker analyze: a square lattice file gives n4 = n_l = 1 (every
# loop a square, Euler on the torus); a broken file exits 2 with one line
# naming the file and line. Called as: test_analyze_cli.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
build=$2
worker=$build/worker/rheosweep-worker
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
python3 - "$dir/square.xyz" <<'PY'
import sys
m = 6
with open(sys.argv[1], "w") as f:
    f.write(f"{m*m}\nLattice=\"{m} 0 0 0 {m} 0 0 0 1\" Properties=species:S:1:pos:R:2:radius:R:1 pbc=\"T T F\" strain=0\n")
    for j in range(m):
        for i in range(m):
            f.write(f"A {i+0.5} {j+0.5} 0.52\n")
PY
"$worker" analyze "$dir/square.xyz" --observables loops,connectivity,snapshot --snapshot-prefix "$dir/snap" > "$dir/out.json"
python3 - "$dir/out.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
o = j["observables"]
assert abs(o["n4"]["mean"] - 1.0) < 1e-12, o["n4"]
assert abs(o["n_loops"]["mean"] - 1.0) < 1e-12, o["n_loops"]
assert o["euler_defect"]["mean"] == 0, o["euler_defect"]
assert "P_q" in j["functions"], j["functions"].keys()
PY
for ext in xyz contacts.dat png svg; do test -s "$dir/snap.$ext"; done
printf '3\nLattice="5 0 0 0 5 0 0 0 1" Properties=pos:R:2:radius:R:1\n1 1 0.5\n' > "$dir/short.xyz"
set +e
"$worker" analyze "$dir/short.xyz" --observables loops > "$dir/o" 2> "$dir/e"
rc=$?
set -e
test "$rc" -eq 2
test "$(wc -l < "$dir/e")" -eq 1
grep -q "short.xyz:4: file ends after 1 of 3 particle lines" "$dir/e"
test ! -s "$dir/o"
echo "analyze CLI ok"
