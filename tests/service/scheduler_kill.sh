#!/usr/bin/env bash
# The scheduler killed with SIGKILL mid-sweep and restarted on the same file:
# the sweep finishes, nothing it acknowledged is lost, and no job completes
# twice. Two workers keep running through the outage; libzmq redials, or they
# notice the silence (3 heartbeats) and reconnect with a fresh socket; either
# way they say hello again and deliver what they hold.
# Leases (5 s) outlive the outage, so the running jobs stay with their workers.
# Args: $1 source dir, $2 build dir.
set -euo pipefail
build=$(cd "${2:?build dir}" && pwd)
source "$(dirname "$0")/service_lib.bash"

db=$base/s.db
ep=ipc://$base/s.ipc
# Six jobs of about 1 s each (rel_error 1e-6: they run to strain_max).
"$rheosweep" submit --db "$db" --sweep crash --phi 0.78,0.80 --rate 5e-3,1e-2,1.5e-2 \
  --set n=64 --set run.strain_max=20 --set run.strain_transient_min=1 --set run.rel_error=1e-6 >/dev/null
start serve1 "$rheosweep" serve --db "$db" --bind "$ep" --lease 5
s1=$last_pid
wait_for 10 "the scheduler socket" test -S "$base/s.ipc"
for k in 1 2; do
  start "worker$k" "$worker" --connect "$ep" --checkpoint-interval 0.3 --worker-id "w$k" --idle-exit 8
done

wait_for 60 "a first result" bash -c "[[ \$(sqlite3 -readonly '$db' \"SELECT count(*) FROM jobs WHERE state = 'done'\" 2>/dev/null) -ge 1 ]]"
kill -9 "$s1"
wait "$s1" 2>/dev/null || true
done_at_kill=$(sql "SELECT count(*) FROM jobs WHERE state = 'done'")
sleep 1.5  # the workers carry on; a job may finish while nobody listens
start serve2 "$rheosweep" serve --db "$db" --bind "$ep" --lease 5

wait_for 90 "all six jobs done" bash -c "[[ \$(sqlite3 -readonly '$db' \"SELECT count(*) FROM jobs WHERE state = 'done'\" 2>/dev/null) -eq 6 ]]"

# Every result a worker saw acknowledged, by either scheduler, is stored.
acked=$(grep -ho "result of job [0-9a-f]* attempt [0-9]* acknowledged" "$base"/worker*.log | awk '{print $4}' | sort -u)
[[ $(wc -l <<<"$acked") -eq 6 ]] || fail "expected 6 acknowledged results, got: $acked"
for j in $acked; do
  [[ $(sql "SELECT state FROM jobs WHERE id = '$j'") == done ]] || fail "acknowledged job $j is not done"
done
# No job completed twice: one completion event and one result row per job.
[[ $(sql "SELECT count(*) FROM results") -eq 6 ]] || fail "expected 6 result rows"
twice=$(sql "SELECT job_id FROM events WHERE kind = 'complete' GROUP BY job_id HAVING count(*) > 1")
[[ -z $twice ]] || fail "completed twice: $twice"
[[ $(sql "SELECT count(*) FROM events WHERE kind = 'complete'") -eq 6 ]] || fail "expected 6 completion events"
# The restart mattered: the second scheduler stored results of its own.
(( done_at_kill < 6 )) || fail "the sweep had finished before the kill"
grep -q "attempt 1 budget_exhausted\|attempt 1 converged" "$base/serve2.log" || fail "serve2 stored no result"
rows=$("$rheosweep" results --db "$db" --format json | python3 -c "import json,sys; print(len(json.load(sys.stdin)))")
[[ $rows -eq 6 ]] || fail "results --format json: $rows rows"
echo "PASS: $done_at_kill done at the kill, 6 after the restart, each completed once"
