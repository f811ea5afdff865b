#!/usr/bin/env bash
# A scheduler and its worker stopped together with SIGSTOP (as Ctrl-Z stops
# a foreground process group, or a suspended machine stops everything) for
# longer than the worker's --exit-on-silence limit and the lease, then
# continued. The worker must see that it was stopped itself (the gap in its
# own loop) rather than that the scheduler went silent: it reconnects, takes
# its job again (from the checkpoint: the lease expired meanwhile) and the
# job finishes. (Before, a stop that landed in the worker's 20 ms poll, where
# it spends nearly all its time, was noticed only after the silence check on
# waking, so the worker exited: "scheduler silent for N s; exiting".)
# Args: $1 source dir, $2 build dir.
set -euo pipefail
build=$(cd "${2:?build dir}" && pwd)
source "$(dirname "$0")/service_lib.bash"

db=$base/s.db
ep=ipc://$base/s.ipc
# About 10 s of shearing at n = 256; rel_error 1e-6 is never met.
"$rheosweep" submit --db "$db" --sweep s --phi 0.8 --rate 0.01 --set n=256 --set run.strain_max=300 \
  --set run.rel_error=1e-6 >/dev/null
start serve "$rheosweep" serve --db "$db" --bind "$ep" --lease 2
serve_pid=$last_pid
wait_for 10 "the scheduler socket" test -S "$base/s.ipc"
start worker "$worker" --connect "$ep" --checkpoint-interval 0.5 --exit-on-silence 4 --idle-exit 3 --worker-id w
worker_pid=$last_pid
wait_for 30 "a checkpoint" bash -c "[[ \$(sqlite3 -readonly '$db' 'SELECT count(*) FROM checkpoints' 2>/dev/null) -ge 1 ]]"

kill -STOP "$serve_pid" "$worker_pid"
sleep 6  # past the silence limit (4 s) and the lease (2 s)
kill -CONT "$worker_pid" "$serve_pid"

wait_for 90 "the job to finish" bash -c "[[ \$(sqlite3 -readonly '$db' 'SELECT state FROM jobs' 2>/dev/null) == done ]] || ! kill -0 $worker_pid 2>/dev/null"
grep -q "silent for 4 s; exiting" "$base/worker.log" && fail "the worker took its own stop for the scheduler's silence"
[[ $(sql "SELECT state FROM jobs") == done ]] || fail "the job is $(sql "SELECT state FROM jobs")"
grep -q "did not run for" "$base/worker.log" || fail "the worker did not notice its stop"
echo "PASS"
