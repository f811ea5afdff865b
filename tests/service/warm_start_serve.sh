#!/usr/bin/env bash
# Warm start under `serve`: warm start is a property of the sweep,
# recorded by `submit --warm-start`, and the daemon applies it like `run`.
# Two workers are connected and idle before a 1 phi x 3 rate grid arrives, so
# without the hold the second worker would take the 1e-3 job at once, while
# 1e-2 runs. With it:
#  - each lower-rate job is leased only after its higher-rate source's result
#    is stored (the store's event sequence);
#  - it starts from that source's final state: one `warm-start` event naming
#    the source, the start it was sent is the source's stored final state,
#    its result names the source (notes.warm_start), and its strain continues
#    from the source's;
#  - every job is done, and neither the broker nor an idle worker spins the
#    CPU while a job waits (each process's CPU time from /proc).
# Args: $1 source dir, $2 build dir.
set -euo pipefail
build=$(cd "${2:?build dir}" && pwd)
source "$(dirname "$0")/service_lib.bash"

db=$base/s.db
ep=ipc://$base/s.ipc
hz=$(getconf CLK_TCK)
cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }  # utime + stime

t0=$SECONDS
start serve "$rheosweep" serve --db "$db" --bind "$ep" --lease 10
serve_pid=$last_pid
wait_for 10 "the scheduler socket" test -S "$base/s.ipc"
worker_pids=()
for w in first second; do
  start "$w" "$worker" --connect "$ep" --checkpoint-interval 5 --worker-id "$w"
  worker_pids+=("$last_pid")
done
for w in first second; do
  wait_for 10 "worker $w's hello" grep -q "hello from worker $w " "$base/serve.log"
done
sleep 1  # both idle, asking for work

# Steps per job: 2 / (rate * dt 0.05), 4000 to 400000 at N = 100: ~3 s in all.
# rel_error 1e-6 is never met, so every job runs to its strain budget
# (budget_exhausted, a steady state: a usable source).
"$rheosweep" submit --db "$db" --sweep ws --phi 0.80 --rate 1e-4:1e-2:3log --warm-start \
  --set n=100 --set run.strain_max=2 --set run.strain_transient_min=0.5 --set run.rel_error=1e-6 >"$base/submit.out"
grep -q "3 added, 0 existing (1 phi x 3 rates, warm start)" "$base/submit.out" || fail "submit: $(cat "$base/submit.out")"
[[ $(sql "SELECT warm_start FROM sweeps WHERE name = 'ws'") == 1 ]] || fail "the sweep does not record warm start"

wait_for 60 "all three jobs done" \
  bash -c "[[ \$(sqlite3 -readonly '$db' \"SELECT count(*) FROM jobs WHERE state = 'done'\" 2>/dev/null) -eq 3 ]]"
wall_ticks=$(( (SECONDS - t0 + 1) * hz ))

id_at() { sql "SELECT id FROM jobs WHERE abs(rate - $1) < 1e-9"; }
top=$(id_at 1e-2)
mid=$(id_at 1e-3)
low=$(id_at 1e-4)
seq_of() { sql "SELECT min(seq) FROM events WHERE job_id = '$1' AND kind = '$2'"; }
for pair in "$top $mid" "$mid $low"; do
  read -r src job <<<"$pair"
  leased=$(seq_of "$job" lease)
  completed=$(seq_of "$src" complete)
  (( leased > completed )) ||
    fail "job $job was leased (event $leased) before its source $src finished (event $completed)"
  [[ $(sql "SELECT count(*) FROM events WHERE job_id = '$job' AND kind = 'lease'") == 1 ]] ||
    fail "job $job was leased more than once"
  ev=$(sql "SELECT text FROM events WHERE job_id = '$job' AND kind = 'warm-start'")
  [[ $ev == "from $src" ]] || fail "job $job should record its source $src, got '$ev'"
  [[ $(sql "SELECT hex(w.xyz) = hex(f.xyz) FROM warm_starts w, final_states f
            WHERE w.job_id = '$job' AND f.job_id = '$src'") == 1 ]] ||
    fail "job $job was not sent its source's final state"
  sql "SELECT json FROM results WHERE job_id = '$src'" >"$base/src.json"
  sql "SELECT json FROM results WHERE job_id = '$job'" >"$base/job.json"
  python3 - "$base/src.json" "$base/job.json" "$src" <<'PY' || fail "job $job's result does not show its warm start"
import json, sys
src, job = (json.load(open(p)) for p in sys.argv[1:3])
assert job["notes"]["warm_start"] == sys.argv[3], job["notes"]
assert job["job"]["init"]["from_file"] == "", job["job"]["init"]
assert job["status"] == "budget_exhausted", job["status"]
# The state carries its accumulated strain over: this job's own budget of 2
# comes on top of the source's final strain.
assert job["strain"] > src["strain"] + 1.9, (job["strain"], src["strain"])
PY
done
[[ $(sql "SELECT count(*) FROM events WHERE job_id = '$top' AND kind = 'warm-start'") == 0 ]] ||
  fail "the top of the chain has no source"

# CPU: the broker polls the queue every 250 ms while jobs wait, and an idle
# worker blocks on its socket. A busy loop would cost a whole core over the
# run; allow a fifth. A worker's CPU is at most its jobs' wall time (the
# runner is one thread) plus that fifth of the time it was idle.
serve_cpu=$(cpu_ticks "$serve_pid")
(( serve_cpu * 5 < wall_ticks )) || fail "serve used $serve_cpu of $wall_ticks clock ticks: a busy loop?"
for k in 0 1; do
  w=$([[ $k == 0 ]] && echo first || echo second)
  cpu=$(cpu_ticks "${worker_pids[$k]}")
  job_s=$(sqlite3 -readonly "$db" "SELECT coalesce(sum(r.wall_s), 0) FROM results r JOIN events e ON e.job_id = r.job_id
           AND e.kind = 'lease' AND e.text LIKE '% to $w%'")
  python3 - "$cpu" "$hz" "$job_s" "$wall_ticks" "$w" <<'PY' || fail "worker $w spun while idle"
import sys
cpu, hz, job_s, wall, w = int(sys.argv[1]) / int(sys.argv[2]), int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]) / int(sys.argv[2]), sys.argv[5]
idle = max(0.0, wall - job_s)
print(f"worker {w}: {cpu:.2f} s CPU, {job_s:.2f} s in jobs, {idle:.1f} s idle")
sys.exit(0 if cpu <= job_s + 0.2 * idle + 0.3 else 1)
PY
done
echo "serve: $((serve_cpu * 100 / wall_ticks)) % of one core over $((wall_ticks / hz)) s"
echo "PASS"
