#!/usr/bin/env bash
# rheosweep submit / status / results / cancel / resume on a real SQLite file:
# a 2 x 3 grid is six jobs, resubmitting it (as flags or as a grid file with
# the same meaning) adds none, and every results format carries the six jobs
# with job_id, sweep, phi, rate, state and NAME / NAME_err columns.
set -euo pipefail
build=$2
rs="$build/scheduler/rheosweep"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
db="$tmp/s.db"
fail() { echo "FAIL: $*" >&2; exit 1; }

for cmd in submit status results resume cancel extend; do
  "$rs" "$cmd" --help >/dev/null || fail "$cmd --help exits non-zero"
done

out=$("$rs" submit --db "$db" --sweep s1 --phi 0.78,0.79 --rate 1e-5:1e-3:3log --set run.strain_max=3 --set n=64)
[[ "$out" == "sweep s1: 6 added, 0 existing (2 phi x 3 rates)" ]] || fail "first submit: $out"
out=$("$rs" submit --db "$db" --sweep s1 --phi 0.78:0.79:0.01 --rate 1e-5,1e-4,1e-3 --set n=64 run.strain_max=3)
[[ "$out" == "sweep s1: 0 added, 6 existing (2 phi x 3 rates)" ]] || fail "resubmit as a range: $out"
cat >"$tmp/grid.json" <<'JSON'
{"sweep": "s2", "phi": [0.78, 0.79], "rate": "1e-5:1e-3:3log", "set": {"run.strain_max": 3, "n": 64}}
JSON
out=$("$rs" submit --db "$db" --grid "$tmp/grid.json")
[[ "$out" == "sweep s2: 0 added, 6 existing (2 phi x 3 rates)" ]] || fail "grid file: $out"

out=$("$rs" status --db "$db")
grep -q "6 jobs  queued 6  running 0  done 0  failed 0  cancelled 0" <<<"$out" || fail "status: $out"
grep -q "ETA unknown" <<<"$out" || fail "status claims an ETA without completions: $out"
out=$("$rs" status --db "$db" --sweep s2)
grep -q "sweep s2: 6 jobs  queued 6" <<<"$out" || fail "status --sweep: $out"

"$rs" results --db "$db" --format json >"$tmp/r.json"
/usr/bin/python3 - "$tmp/r.json" <<'PY'
import json, sys
rows = json.load(open(sys.argv[1]))
assert isinstance(rows, list) and len(rows) == 6, rows
for r in rows:
    for key in ("job_id", "sweep", "phi", "rate", "state", "sigma", "sigma_err", "p", "p_err", "eta", "eta_err",
                "mu_m", "mu_m_err", "z", "z_err"):
        assert key in r, key
    assert r["state"] == "queued" and r["sigma"] is None and len(r["job_id"]) == 64
assert sorted({r["phi"] for r in rows}) == [0.78, 0.79]
assert sorted({r["rate"] for r in rows}) == [1e-5, 1e-4, 1e-3]
PY
lines=$("$rs" results --db "$db" --format csv | wc -l)
[[ "$lines" == 7 ]] || fail "csv: $lines lines, want header + 6"
"$rs" results --db "$db" --format csv | head -1 | grep -q "^job_id,sweep,phi,rate,state," || fail "csv header"
n=$("$rs" results --db "$db" --phi 0.78 --rate 1e-4 --format json | /usr/bin/python3 -c 'import json,sys; print(len(json.load(sys.stdin)))')
[[ "$n" == 1 ]] || fail "results --phi --rate filter: $n rows"
"$rs" results --db "$db" --sweep s2 | grep -q "^job  *sweep  *phi  *rate  *state" || fail "table header"

out=$("$rs" cancel --db "$db" --sweep s1)
[[ "$out" == "6 jobs cancelled in sweep s1" ]] || fail "cancel: $out"
n=$("$rs" results --db "$db" --state cancelled --format json | /usr/bin/python3 -c 'import json,sys; print(len(json.load(sys.stdin)))')
[[ "$n" == 6 ]] || fail "results --state cancelled: $n rows"
out=$("$rs" resume --db "$db" --sweep s1)
[[ "$out" == "6 jobs re-queued (0 resume from a checkpoint)" ]] || fail "resume: $out"
out=$("$rs" extend --db "$db" --sweep s1 --rel-error 0.01)
[[ "$out" == "0 finished jobs re-queued with run.rel_error 0.01" ]] || fail "extend with nothing done: $out"
echo ok
