#!/usr/bin/env bash
# `rheosweep run` stopped with SIGSTOP (Ctrl-Z) for longer than its workers'
# 20 s silence limit, then continued: the workers see a stopped parent, not
# a dead one, and carry on; the sweep finishes with its job done. (Before,
# both workers exited after 20 s of silence and the run ended with the job
# queued.)
set -euo pipefail
src="$1"; build="$2"
source "$src/tests/service/service_lib.bash"
db="$base/s.db"
# One job of 1.2e6 steps at N = 300 (rel_error 1e-4 is never met): longer
# than the 3 s before the stop on any machine seen so far.
start run "$rheosweep" run --db "$db" --sweep s --phi 0.80 --rate 1e-3 --set n=300 --set run.rel_error=1e-4 \
  --set run.strain_max=60 --workers 1
run_pid=$last_pid
wait_for 20 "the job to run" bash -c "[[ \$(sqlite3 -readonly '$db' \"SELECT count(*) FROM jobs WHERE state = 'running'\" 2>/dev/null) == 1 ]]"
kill -STOP "$run_pid"
sleep 23
kill -CONT "$run_pid"
wait "$run_pid" || fail "run exited $?: $(tail -5 "$base/run.log")"
[[ $(sql "SELECT state FROM jobs") == done ]] || fail "the job is $(sql "SELECT state FROM jobs") after the run"
grep -q "silent for 20 s; exiting" "$db".run/*.log 2>/dev/null && fail "a worker exited on the stopped parent's silence"
grep -q "all workers exited" "$base/run.log" && fail "the run lost its workers"
echo ok
