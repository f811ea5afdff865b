#!/usr/bin/env bash
# `rheosweep run` end to end: a 2 x 3 grid of small fast jobs (n = 64, rates
# around 1e-2, strain 2) with the embedded scheduler and two worker
# processes finishes, prints progress lines (stdout is not a terminal) and
# the results table, and `rheosweep results --format json` returns six rows,
# each with sigma and its error. Running the same command again adds no job
# (identity = hash of the canonical spec) and leaves the six results as they
# were.
# Args: $1 source dir, $2 build dir.
set -euo pipefail
build=$(cd "${2:?build dir}" && pwd)
source "$(dirname "$0")/service_lib.bash"

db=$base/run.db
cmd=("$rheosweep" run --db "$db" --sweep e2e --phi 0.78,0.80 --rate 5e-3,1e-2,1.5e-2
     --set n=64 --set run.strain_max=2 --set run.strain_transient_min=0.5 --workers 2 --checkpoint-interval 0.2)
"${cmd[@]}" >"$base/run1.log" 2>&1 || fail "rheosweep run exited $?"
grep -q "^sweep e2e: 6 new jobs, 0 already in" "$base/run1.log" || fail "submit line missing"
grep -q "done 6/6, running 0, queued 0" "$base/run1.log" || fail "final progress line missing"
grep -q "^job " "$base/run1.log" || fail "results table missing"

check_rows() {
  "$rheosweep" results --db "$db" --sweep e2e --format json | python3 -c '
import json, sys
rows = json.load(sys.stdin)
assert len(rows) == 6, f"{len(rows)} rows"
for r in rows:
    assert r["state"] == "done", r
    assert r["sigma"] is not None and r["sigma"] > 0, r
    assert r["sigma_err"] is not None and r["sigma_err"] > 0, r
print(json.dumps(sorted((r["job_id"], r["sigma"]) for r in rows)))
'
}
first=$(check_rows) || fail "results after the first run"

"${cmd[@]}" >"$base/run2.log" 2>&1 || fail "second rheosweep run exited $?"
grep -q "^sweep e2e: 0 new jobs, 6 already in" "$base/run2.log" || fail "resubmission added jobs"
second=$(check_rows) || fail "results after the second run"
[[ $first == "$second" ]] || fail "results changed on resubmission"

# The sweep's name alone carries on with it (here: nothing left to run, the
# table is printed); an unknown sweep is refused in one line.
"$rheosweep" run --db "$db" --sweep e2e --workers 2 >"$base/run3.log" 2>&1 || fail "run --sweep e2e exited $?"
[[ $(check_rows) == "$first" ]] || fail "results changed on run --sweep"
rc=0
"$rheosweep" run --db "$db" --sweep nosuch >"$base/run4.log" 2>&1 || rc=$?
[[ $rc -eq 2 ]] || fail "run --sweep nosuch exited $rc, expected 2"
grep -q "^--sweep: no sweep named \"nosuch\"" "$base/run4.log" || fail "no one-line reason for an unknown sweep"
echo "PASS"
