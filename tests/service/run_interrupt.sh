#!/usr/bin/env bash
# Ctrl-C on `rheosweep run` stops cleanly and the same command resumes:
# SIGINT while the jobs run -> the workers checkpoint and hand their jobs
# back (events "release"), the command exits 130 saying how to resume, and
# no job is left running. The same command then finishes the sweep, the
# handed-back jobs resuming from their checkpoints.
# Args: $1 source dir, $2 build dir.
set -euo pipefail
build=$(cd "${2:?build dir}" && pwd)
source "$(dirname "$0")/service_lib.bash"

db=$base/run.db
# Two jobs of a few seconds each (rel_error 1e-6: they run to strain_max;
# N = 128 to strain 200 at rates 1e-2 and 5e-3 is 0.5e8 and 1e8
# particle-steps), long enough that neither finishes before the interrupt
# even on a fast engine.
cmd=("$rheosweep" run --db "$db" --sweep intr --phi 0.8 --rate 1e-2,5e-3 --set n=128 --set run.strain_max=200
     --set run.strain_transient_min=1 --set run.rel_error=1e-6 --workers 2 --checkpoint-interval 0.2)
start run1 "${cmd[@]}"
r1=$last_pid
wait_for 30 "both jobs checkpointed" \
  bash -c "[[ \$(sqlite3 -readonly '$db' 'SELECT count(*) FROM checkpoints' 2>/dev/null) -ge 2 ]]"
kill -INT "$r1"
rc=0
wait "$r1" || rc=$?
[[ $rc -eq 130 ]] || fail "interrupted run exited $rc, expected 130"
grep -q "run the same command to resume" "$base/run1.log" || fail "no resume hint"
[[ $(sql "SELECT count(*) FROM jobs WHERE state = 'running'") -eq 0 ]] || fail "jobs left running"
[[ $(sql "SELECT count(*) FROM jobs WHERE state = 'queued'") -eq 2 ]] || fail "jobs not handed back"

"${cmd[@]}" >"$base/run2.log" 2>&1 || fail "resumed run exited $?"
[[ $(sql "SELECT count(*) FROM jobs WHERE state = 'done'") -eq 2 ]] || fail "resumed sweep not done"
[[ $(sql "SELECT count(*) FROM results") -eq 2 ]] || fail "expected 2 results"
[[ $(sql "SELECT count(*) FROM events WHERE kind = 'release'") -eq 2 ]] || fail "expected 2 release events"
[[ $(sql "SELECT count(*) FROM events WHERE kind = 'lease' AND text LIKE 'attempt 2 %from checkpoint%'") -eq 2 ]] ||
  fail "attempt 2 did not resume from the checkpoints"
echo "PASS"
