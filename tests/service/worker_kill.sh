#!/usr/bin/env bash
# A worker killed with SIGKILL mid-job loses only the work since its last
# checkpoint: its lease (2 s) expires, the job is re-leased to another worker
# that resumes from the checkpoint, and the result equals, bit for bit, the
# one an uninterrupted run of the same job gives (README.md "Promises": same binary,
# same machine). Compared: status, strain, steps, every observable and
# function, from the full result JSON.
# Args: $1 source dir, $2 build dir.
set -euo pipefail
build=$(cd "${2:?build dir}" && pwd)
source "$(dirname "$0")/service_lib.bash"

db=$base/s.db
ep=ipc://$base/s.ipc
# About 3 s of shearing at n = 64; rel_error 1e-6 is never met, so the job
# runs to strain_max and the two runs stop at the same step.
sets=(--set n=64 --set seed=11 --set run.strain_max=100 --set run.strain_transient_min=1 --set run.rel_error=1e-6)
"$rheosweep" submit --db "$db" --sweep kill --phi 0.8 --rate 0.01 "${sets[@]}" >/dev/null
start serve "$rheosweep" serve --db "$db" --bind "$ep" --lease 2
wait_for 10 "the scheduler socket" test -S "$base/s.ipc"

start worker1 "$worker" --connect "$ep" --checkpoint-interval 0.2 --worker-id first
w1=$last_pid
# Killed once a checkpoint past strain 20 is stored (mid-job, not at its start).
wait_for 30 "a checkpoint past strain 20" \
  bash -c "[[ \$(sqlite3 -readonly '$db' 'SELECT count(*) FROM checkpoints WHERE strain > 20' 2>/dev/null) -ge 1 ]]"
kill -9 "$w1"
wait "$w1" 2>/dev/null || true
cp_strain=$(sql "SELECT strain FROM checkpoints")
[[ $(sql "SELECT state FROM jobs") == running ]] || fail "job not running after the kill"

start worker2 "$worker" --connect "$ep" --checkpoint-interval 0.2 --worker-id second --idle-exit 5
wait_for 60 "the job to finish" bash -c "[[ \$(sqlite3 -readonly '$db' 'SELECT state FROM jobs' 2>/dev/null) == done ]]"
grep -q "expired; re-queued with its checkpoint" "$base/serve.log" || fail "lease expiry not logged"
grep -q "attempt 2 -> second (from checkpoint" "$base/serve.log" || fail "attempt 2 did not resume from the checkpoint"
[[ $(sql "SELECT count(*) FROM results") == 1 ]] || fail "expected one result row"
sql "SELECT json FROM results" >"$base/resumed.json"

# The same job, never interrupted, with no scheduler.
python3 - "$base/job.json" <<'PY'
import json, sys
json.dump({"phi": 0.8, "rate": 0.01, "n": 64, "seed": 11,
           "run": {"strain_max": 100, "strain_transient_min": 1, "rel_error": 1e-6}}, open(sys.argv[1], "w"))
PY
"$worker" run "$base/job.json" --out "$base/straight.json" 2>"$base/straight.log"

python3 - "$base/resumed.json" "$base/straight.json" "$cp_strain" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for key in ("status", "strain", "steady_state_strain", "steps", "target_met", "observables", "functions", "job"):
    if a.get(key) != b.get(key):
        sys.exit(f"FAIL: '{key}' differs between the resumed and the uninterrupted run")
print(f"resumed from the checkpoint at strain {float(sys.argv[3]):.1f}: "
      f"{len(a['observables'])} observables identical, steps {a['steps']}")
PY
echo "PASS"
