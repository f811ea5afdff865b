#!/usr/bin/env bash
# The life of an embedded `rheosweep run` (docs/protocol.md, "rheosweep run"):
# 1. a second `run` on the same store, 0.5 s after the first, is refused with
#    one line naming the holder, and leaves the first one's jobs alone;
# 2. `kill -9` of `run`: its workers exit on their own (PR_SET_PDEATHSIG,
#    then the stop path), and the next `run` removes the dead run's temporary
#    directory and finishes the sweep;
# 3. a store that fails while `run` watches it: one line and exit 1, the
#    workers stopped (before the fix: std::terminate, workers left running);
# 4. an ipc path too long to bind: one line and exit 1, nothing started.
# Args: $1 source dir, $2 build dir.
set -euo pipefail
build=$(cd "${2:?build dir}" && pwd)
source "$(dirname "$0")/service_lib.bash"

db=$base/s.db
export TMPDIR=$base/tmp  # run's private directories go here, where we can see them
mkdir -p "$TMPDIR"
# One job of about 30 s of shearing at n = 64: long enough to be running
# when the second run starts and when the first is killed.
grid=(--sweep life --phi 0.8 --rate 0.01 --set n=64 --set seed=3 --set run.strain_max=1000
      --set run.strain_transient_min=1 --set run.rel_error=1e-6)
workers_of() {  # pids of live rheosweep-worker processes spawned by run pid $1
  pgrep -f -- "rheosweep-worker .*--worker-id run-$1-" || true
}
no_workers_of() { [[ -z $(workers_of "$1") ]]; }

# 1. Two runs on one store.
start run1 "$rheosweep" run --db "$db" --workers 1 --checkpoint-interval 0.5 "${grid[@]}"
run1=$last_pid
wait_for 30 "the job to be running" bash -c "[[ \$(sqlite3 -readonly '$db' 'SELECT state FROM jobs' 2>/dev/null) == running ]]"
sleep 0.5
set +e
"$rheosweep" run --db "$db" --workers 1 "${grid[@]}" >"$base/run2.log" 2>&1
rc=$?
set -e
[[ $rc -eq 1 ]] || fail "second run exited $rc, expected 1"
grep -q "another \`rheosweep run\` (pid $run1) is running on this store" "$base/run2.log" ||
  fail "second run's message: $(cat "$base/run2.log")"
[[ $(sql "SELECT attempt FROM jobs") == 1 ]] || fail "the second run touched the running job"
echo "[${SECONDS}s] 1. second run refused: $(tail -n 1 "$base/run2.log")"

# 2. kill -9 of the run: its workers follow it.
run_dir=$(ls -d "$TMPDIR"/rheosweep-run-* | head -n 1)
[[ -f $run_dir/run.pid ]] || fail "no pid file in $run_dir"
[[ -n $(workers_of "$run1") ]] || fail "no worker of run $run1 found"
echo "[${SECONDS}s] killing run $run1"
kill -9 "$run1"
wait "$run1" 2>/dev/null || true
wait_for 20 "the orphaned workers to exit" no_workers_of "$run1"
echo "[${SECONDS}s] its workers are gone"
[[ -d $run_dir ]] || fail "temporary directory vanished before the next run"
# Shorten the job (and drop its checkpoint, which is past the new budget) so
# that the next run finishes it soon.
sqlite3 "$db" "UPDATE jobs SET spec = json_set(spec, '$.run.strain_max', 3.0); DELETE FROM checkpoints"
"$rheosweep" run --db "$db" --sweep life --workers 1 --checkpoint-interval 0.5 >"$base/run3.log" 2>&1 ||
  fail "third run failed: $(tail -n 5 "$base/run3.log")"
[[ ! -d $run_dir ]] || fail "stale temporary directory $run_dir left behind"
[[ $(sql "SELECT state FROM jobs") == done ]] || fail "job not done after the third run"
echo "[${SECONDS}s] 2. orphaned workers exited; stale $run_dir removed; the sweep finished"

# 3. The store fails under `run` while it watches (here its sweep is removed
#    by another process, so the next status query throws).
"$rheosweep" submit --db "$db" --sweep busy --phi 0.8 --rate 0.02 --set n=64 --set run.strain_max=1000 \
  --set run.strain_transient_min=1 --set run.rel_error=1e-6 >/dev/null
start run4 "$rheosweep" run --db "$db" --sweep busy --workers 1
run4=$last_pid
wait_for 30 "the busy job to be running" bash -c "[[ \$(sqlite3 -readonly '$db' \"SELECT state FROM jobs j WHERE rate = 0.02\" 2>/dev/null) == running ]]"
[[ -n $(workers_of "$run4") ]] || fail "no worker of run $run4 found"
sqlite3 "$db" >/dev/null "PRAGMA busy_timeout = 5000; DELETE FROM sweep_jobs WHERE sweep_id = (SELECT id FROM sweeps WHERE name = 'busy'); DELETE FROM sweeps WHERE name = 'busy'"
set +e
wait "$run4"
rc=$?
set -e
[[ $rc -eq 1 ]] || fail "run whose store failed exited $rc, expected 1 ($(tail -n 3 "$base/run4.log"))"
grep -q "rheosweep run: .*no sweep named.*workers stopped" "$base/run4.log" || fail "message: $(tail -n 3 "$base/run4.log")"
[[ -z $(workers_of "$run4") ]] || fail "workers of run $run4 left running"
echo "[${SECONDS}s] 3. store failure under run: $(grep 'rheosweep run:' "$base/run4.log")"

# 4. An ipc path too long for a socket address: refused before anything starts.
long=$base/$(printf 'd%.0s' {1..120})
mkdir -p "$long"
set +e
TMPDIR=$long "$rheosweep" run --db "$db" --sweep life --workers 1 >"$base/run5.log" 2>&1
rc=$?
set -e
[[ $rc -eq 1 ]] || fail "run with an unbindable endpoint exited $rc, expected 1"
grep -q "cannot start the broker on ipc://" "$base/run5.log" || fail "message: $(cat "$base/run5.log")"
echo "[${SECONDS}s] 4. unbindable endpoint: $(head -c 120 "$base/run5.log")..."
echo "PASS"
