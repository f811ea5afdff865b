#!/usr/bin/env bash
# rheosweep plan: a mixed grid's per-job prediction, totals and makespans
# (table and JSON agree with each other and with the list schedule's rules:
# chains from high to low rate under --warm-start, lpt no longer than rate
# order here), bad options refused with one line, and a store's finished job
# learned from (a real `rheosweep run` of one tiny job).
set -euo pipefail
build=$2
rs="$build/scheduler/rheosweep"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

grid=(--sweep mixed --phi 0.78,0.80 --rate 1e-5:1e-2:4log --set n=64)
out=$("$rs" plan "${grid[@]}" --workers 2)
grep -q "plan of sweep mixed: 2 phi x 4 rates, 8 jobs; model prior only" <<<"$out" || fail "header: $out"
[[ $(grep -cE "^0\.(78|8) " <<<"$out") == 8 ]] || fail "8 job lines: $out"
grep -q "^total: .* CPU-hours" <<<"$out" || fail "total: $out"
grep -qE "^makespan on 2 workers: [0-9]+ s \(lpt order\), [0-9]+ s \(rate order\)" <<<"$out" || fail "makespan: $out"

for warm in "" --warm-start; do
  "$rs" plan "${grid[@]}" --workers 2 --format json $warm >"$tmp/plan.json"
  /usr/bin/python3 - "$tmp/plan.json" "$warm" <<'PY'
import json, sys
p = json.load(open(sys.argv[1])); warm = sys.argv[2] == "--warm-start"
jobs = p["jobs"]
assert len(jobs) == 8 and p["workers"] == 2 and p["warm_start"] == warm, p
assert abs(sum(j["cpu_s"] for j in jobs) - 3600 * p["cpu_hours"]) < 1e-6 * 3600 * p["cpu_hours"]
for j in jobs:
    assert j["strain"] <= 50 + 1e-9 and j["ends_by"] in ("target", "floor", "strain_max"), j
    assert abs(j["particle_steps"] - 64 * j["steps"]) < 1e-6 * j["particle_steps"], j
ms = p["makespan_s"]
end = max(j["start_s"] + j["cpu_s"] for j in jobs)
assert abs(end - ms["lpt"]) <= 1e-6 * ms["lpt"], (end, ms)
# The two early points (each phi's 1e-2) come first.
assert {(j["phi"], j["rate"]) for j in jobs[:2]} == {(0.78, 1e-2), (0.8, 1e-2)}, jobs[:2]
if warm:
    # Each job starts after the next higher rate of its phi has finished.
    for j in jobs:
        above = [k for k in jobs if k["phi"] == j["phi"] and k["rate"] > j["rate"]]
        if above:
            src = min(above, key=lambda k: k["rate"])
            assert j["start_s"] >= src["start_s"] + src["cpu_s"] - 1e-6, (j, src)
else:
    assert ms["lpt"] <= ms["rate"] + 1e-9, ms
PY
done

# Bad options: one line, exit 2.
for bad in "--workers 0" "--order fastest" "--format xml" "--db $tmp/none.db"; do
  set +e
  err=$("$rs" plan "${grid[@]}" $bad 2>&1 >/dev/null)
  rc=$?
  set -e
  [[ $rc == 2 ]] || fail "plan $bad: exit $rc"
  [[ $(wc -l <<<"$err") == 1 ]] || fail "plan $bad: not one line: $err"
  grep -q -- "${bad%% *}" <<<"$err" || fail "plan $bad: does not name the option: $err"
done

# Learning from a store: one tiny job run for real.
"$rs" run --db "$tmp/s.db" --sweep tiny --phi 0.80 --rate 1e-2 --set n=64 --set run.strain_max=3 \
  --set run.strain_transient_min=0.5 --workers 1 >"$tmp/run.log" 2>&1 || fail "run: $(cat "$tmp/run.log")"
out=$("$rs" plan --db "$tmp/s.db" "${grid[@]}")
grep -q "model learned from 1 finished jobs in $tmp/s.db" <<<"$out" || fail "learned: $out"
grep -q "particle-steps/s per worker (learned)" <<<"$out" || fail "speed learned: $out"
echo "cli_plan: ok"
