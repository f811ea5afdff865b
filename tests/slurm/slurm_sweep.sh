#!/usr/bin/env bash
# Slurm scale-out, end to end on a single-node Slurm (deploy/slurm/README.md):
#  1. a sweep served by `rheosweep serve` is finished by a job array of
#     workers started with deploy/slurm/workers.sbatch;
#  2. one array task cancelled with scancel while it runs a job: that job is
#     handed back (or its lease expires) and finishes on another worker, from
#     its checkpoint (attempt > 1, resumed at a strain > 0);
#  3. the time limit: one array task submitted with `--time=1 --signal=TERM@45`
#     gets SIGTERM from slurmctld's time-limit check while it runs a job; its
#     worker checkpoints, hands the job back and exits (the task COMPLETED,
#     well inside its minute), and a second task, without the short limit,
#     finishes the job from that very checkpoint.
# Every daemon started here is stopped by its pid in the EXIT trap.
# Args: $1 source dir, $2 build dir. RHEO_SLURM_KEEP=DIR copies a failed
# run's scratch directory (daemon and worker logs, the sweep DB) to DIR.
set -euo pipefail
src=$(cd "${1:?source dir}" && pwd)
build=$(cd "${2:?build dir}" && pwd)
rheosweep=$build/scheduler/rheosweep
worker=$build/worker/rheosweep-worker
for b in "$rheosweep" "$worker"; do
  [[ -x $b ]] || { echo "FAIL: $b not built" >&2; exit 1; }
done
if [[ $(id -u) -ne 0 ]]; then
  echo "FAIL: the single-node Slurm runs its daemons as root" >&2; exit 1
fi
"$src/deploy/install-deps.sh" --slurm

base=$(mktemp -d /tmp/rheo-slurm.XXXXXX)
chmod 755 "$base"   # munged refuses a socket dir without o+x, and checks its parents
export SLURM_CONF=$base/slurm.conf
daemon_pids=()   # munged, slurmctld, slurmd: read from their pidfiles once started
serve_pid=""
cleanup() {
  local rc=$?
  # scancel first and wait for the steps to end, so no worker outlives the
  # test; then the scheduler; then the daemons, by pid, newest first (slurmd,
  # slurmctld, munged).
  if [[ ${#array_jobs[@]} -gt 0 ]]; then
    timeout 5 scancel --quiet "${array_jobs[@]}" 2>/dev/null || true
    for _ in $(seq 60); do
      [[ -z $(timeout 5 squeue -h 2>/dev/null) ]] && break
      sleep 0.25
    done
  fi
  [[ -n "$serve_pid" ]] && kill "$serve_pid" 2>/dev/null && wait "$serve_pid" 2>/dev/null || true
  local i
  for ((i = ${#daemon_pids[@]} - 1; i >= 0; i--)); do kill "${daemon_pids[i]}" 2>/dev/null || true; done
  for _ in $(seq 50); do
    local alive=0 p
    for p in "${daemon_pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [[ $alive -eq 0 ]] && break
    sleep 0.1
  done
  if [[ $rc -ne 0 ]]; then
    echo "--- logs ($base) ---" >&2
    tail -n 30 "$base"/serve.log "$base"/out/*.out >&2 2>/dev/null || true
    grep -v 'debug' "$base"/slurmctld.log | tail -n 30 >&2 2>/dev/null || true
    [[ -n ${RHEO_SLURM_KEEP:-} ]] && cp -r "$base" "$RHEO_SLURM_KEEP" 2>/dev/null || true
  fi
  rm -rf "$base"
  exit $rc
}
array_jobs=()
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# wait_for SECONDS DESCRIPTION COMMAND...: polls COMMAND every 0.25 s.
wait_for() {
  local t=$1 what=$2; shift 2
  local deadline=$((SECONDS + t))
  until "$@"; do
    (( SECONDS < deadline )) || fail "timed out after ${t}s waiting for $what"
    sleep 0.25
  done
}

# --- single-node Slurm --------------------------------------------------------
mkdir -p "$base"/{munge,state,spool,out}
chmod 755 "$base/munge"
host=$(hostname -s)
node=$(slurmd -C | head -1)
# Ports the kernel says are free (not Slurm's fixed 6817/6818), so two runs
# on one machine, or a real Slurm, do not collide.
free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])'
}
ctld_port=${RHEO_SLURMCTLD_PORT:-$(free_port)}
slurmd_port=${RHEO_SLURMD_PORT:-$(free_port)}
while [[ $slurmd_port == "$ctld_port" ]]; do slurmd_port=$(free_port); done
cat >"$SLURM_CONF" <<EOF
ClusterName=rheotest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$base/munge/munge.socket.2
StateSaveLocation=$base/state
SlurmdSpoolDir=$base/spool
SlurmctldPidFile=$base/slurmctld.pid
SlurmdPidFile=$base/slurmd.pid
SlurmctldLogFile=$base/slurmctld.log
SlurmdLogFile=$base/slurmd.log
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$base/jobcomp.txt
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
KillWait=10
# debug2 logs "Testing job time limits and checkpoints" at each of the
# controller's time-limit checks (every 30 s, fixed in slurmctld): part 3
# times its submission by them, and reads the warning signal it sends.
SlurmctldDebug=debug2
$node State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
mungekey --create --keyfile="$base/munge/munge.key" >/dev/null
chmod 600 "$base/munge/munge.key"
munged --key-file="$base/munge/munge.key" --socket="$base/munge/munge.socket.2" \
       --pid-file="$base/munge/munged.pid" --log-file="$base/munge/munged.log" \
       --seed-file="$base/munge/munged.seed"
started() {  # started PIDFILE: the daemon wrote its pid; remember it
  [[ -s $1 ]] || return 1
  daemon_pids+=("$(cat "$1")")
}
wait_for 10 "munged's pidfile" started "$base/munge/munged.pid"
timeout 20 slurmctld
wait_for 10 "slurmctld's pidfile" started "$base/slurmctld.pid"
timeout 20 slurmd
wait_for 10 "slurmd's pidfile" started "$base/slurmd.pid"
node_idle() { [[ $(timeout 5 sinfo -h -o %T 2>/dev/null) == idle ]]; }
wait_for 30 "the Slurm node to be idle" node_idle
echo "slurm up: $(sinfo -h -o '%N %T %c cpus')"

# --- the scheduler -------------------------------------------------------------
db=$base/sweep.db
endpoint=ipc://$base/scheduler.ipc
# Small jobs for part 1 (well under a second each); longer ones for part 2,
# with a tiny error target so they run their whole strain budget (N = 256 to
# strain 30 at rate 1e-3 is 1.5e8 particle-steps, several seconds each, so a
# task is surely mid-job with a checkpoint when it is cancelled).
"$rheosweep" submit --db "$db" --sweep quick --phi 0.8 --rate 1e-2,2e-2,3e-2,4e-2 \
  --set n=64 --set run.strain_max=1 --set run.strain_transient_min=0.2 >/dev/null
"$rheosweep" serve --db "$db" --bind "$endpoint" >"$base/serve.log" 2>&1 &
serve_pid=$!
wait_for 10 "the scheduler socket" test -S "$base/scheduler.ipc"

# sql QUERY: the store's documented schema (docs/store.md), read-only.
sql() { sqlite3 -readonly -batch -noheader "file:$db?mode=ro" "$@"; }
count_done() { sql "SELECT count(*) FROM jobs j JOIN sweep_jobs s ON s.job_id = j.id
                    JOIN sweeps w ON w.id = s.sweep_id WHERE w.name = '$1' AND j.state = 'done'"; }
# jobcomp/filetxt writes one line per ended array task, "... JobState=S ...
# ArrayJobId=J ArrayTaskId=T ...". task_line J T: that task's line.
task_line() { grep " ArrayJobId=$1 ArrayTaskId=$2 " "$base/jobcomp.txt" 2>/dev/null || true; }
array_finished() {  # array_finished J N: all N tasks of array J have ended
  [[ $(grep -c " ArrayJobId=$1 " "$base/jobcomp.txt" 2>/dev/null || true) -ge $2 ]]
}
# results_done SWEEP N: `rheosweep results` lists N jobs of SWEEP, all done,
# each with sigma and its error.
results_done() {
  "$rheosweep" results --db "$db" --sweep "$1" --format json | /usr/bin/python3 -c '
import json, sys
rows, n = json.load(sys.stdin), int(sys.argv[1])
bad = [r["job_id"][:12] for r in rows if r["state"] != "done" or r["sigma"] is None or r["sigma_err"] is None]
sys.exit(f"{len(rows)} rows, expected {n}; not done or no sigma: {bad}" if len(rows) != n or bad else 0)' "$2"
}
submit_workers() {  # submit_workers ARRAY IDLE_EXIT [EXTRA WORKER ARGS [SBATCH OPTIONS...]]
  RHEO_ENDPOINT=$endpoint RHEO_WORKER=$worker RHEO_IDLE_EXIT=$2 RHEO_WORKER_ARGS=${3:-} \
    timeout 10 sbatch --parsable --array="$1" --output="$base/out/w-%A_%a.out" "${@:4}" \
    "$src/deploy/slurm/workers.sbatch"
}

# --- 1. an array of workers finishes a sweep and exits when idle ----------------
t0=$SECONDS
jid=$(submit_workers 0-1 2)
array_jobs+=("$jid")
quick_done() { [[ $(count_done quick) -eq 4 ]]; }
wait_for 40 "the 4 jobs of sweep quick" quick_done
wait_for 30 "both array tasks to exit on their own (idle exit)" array_finished "$jid" 2
for t in 0 1; do
  [[ $(task_line "$jid" $t) == *JobState=COMPLETED* ]] ||
    fail "array task ${jid}_$t did not complete cleanly: $(task_line "$jid" $t)"
done
results_done quick 4 || fail "rheosweep results: sweep quick is not complete"
"$rheosweep" status --db "$db" --sweep quick | head -n 1
workers_seen=$(sql "SELECT count(DISTINCT substr(text, instr(text, ' to ') + 4)) FROM events WHERE kind = 'lease'")
echo "part 1: sweep quick done by array $jid in $((SECONDS - t0)) s, leases to $workers_seen worker(s)"

# --- 2. scancel one array task mid-job: its job finishes elsewhere, from its checkpoint
"$rheosweep" submit --db "$db" --sweep long --phi 0.8 --rate 1e-3,1.1e-3 \
  --set n=256 --set run.strain_max=30 --set run.strain_transient_min=0.5 --set run.rel_error=1e-6 >/dev/null
t0=$SECONDS
jid=$(submit_workers 0-1 3 "--checkpoint-interval 0.5")
array_jobs+=("$jid")
victim_job() {  # the job that array task 1 holds, once it has a checkpoint
  sql "SELECT j.id FROM jobs j JOIN checkpoints c ON c.job_id = j.id
       WHERE j.state = 'running' AND j.worker LIKE 'slurm-${jid}_1.%' AND c.strain > 0 LIMIT 1"
}
has_victim() { [[ -n $(victim_job) ]]; }
wait_for 40 "array task ${jid}_1 to run a job and checkpoint it" has_victim
victim=$(victim_job)
timeout 10 scancel "${jid}_1"
echo "part 2: cancelled array task ${jid}_1 while it ran job ${victim:0:12}"
long_done() { [[ $(count_done long) -eq 2 ]]; }
wait_for 60 "both jobs of sweep long, after the scancel" long_done
results_done long 2 || fail "rheosweep results: sweep long is not complete"
attempt=$("$rheosweep" results --db "$db" --sweep long --format json | /usr/bin/python3 -c '
import json, sys
print(next(r["attempt"] for r in json.load(sys.stdin) if r["job_id"] == sys.argv[1]))' "$victim")
resumed=$(sql "SELECT text FROM events WHERE job_id = '$victim' AND kind = 'lease' ORDER BY seq DESC LIMIT 1")
handback=$(sql "SELECT kind || ': ' || text FROM events WHERE job_id = '$victim'
                AND kind IN ('release', 'expire') ORDER BY seq LIMIT 1")
echo "  handed back: $handback"
echo "  last lease:  $resumed"
echo "  finished on attempt $attempt"
(( attempt > 1 )) || fail "job $victim finished on attempt $attempt: it was never re-leased"
[[ $resumed =~ from\ checkpoint\ at\ strain\ ([0-9.e+-]+) ]] ||
  fail "the re-lease of $victim did not resume from a checkpoint: $resumed"
awk -v s="${BASH_REMATCH[1]}" 'BEGIN { exit !(s > 0) }' || fail "resumed at strain ${BASH_REMATCH[1]}, not > 0"
[[ $resumed != *"slurm-${jid}_1."* ]] || fail "the job was resumed by the cancelled task itself"
wait_for 30 "the remaining array task to exit when idle" array_finished "$jid" 2
[[ $(task_line "$jid" 1) == *JobState=CANCELLED* ]] ||
  fail "array task ${jid}_1 is not recorded as cancelled: $(task_line "$jid" 1)"
echo "part 2: done in $((SECONDS - t0)) s"

# --- 3. the time limit: slurmctld's warning signal reaches a worker mid-job -------
# `--time=1 --signal=TERM@45` on the sbatch command line overrides the
# script's --signal=TERM@120 (and gives a 1-minute limit, Slurm's least).
# slurmctld sends the warning signal from its periodic time-limit check, every
# 30 s, at the first check that finds the job within 45 + 30 s of its end
# (it sends up to one period early: "up to 60 seconds earlier", man sbatch);
# a 60 s limit is inside that from the start, so the first check after the
# task starts signals it. That check must come once the worker holds the job
# and has stored a checkpoint (~1.5 s after sbatch here), and long before the
# job can end: so the task is submitted when the next check is 7-11 s away
# (read from the checks slurmctld logs), and the job is N = 256 to strain 250
# at rate 1e-3 with an error target it cannot meet (7 strain/s on one core of
# this machine, idle or beside a busy core: ~35 s; > 18 s even at twice that).
t0=$SECONDS
# next_check_in: seconds until slurmctld's next time-limit check: the last
# logged one + 30 s, or before the first, slurmctld's start (its log's first
# line) + 30 s, as its background loop starts the period when it starts.
next_check_in() {
  local last
  last=$(grep -h 'Testing job time limits' "$base/slurmctld.log" | tail -n 1)
  [[ -n $last ]] || last=$(head -n 1 "$base/slurmctld.log")
  last=$(sed -nE 's/^\[([^]]+)\].*/\1/p' <<<"$last")
  [[ -n $last ]] || return 0
  awk -v l="$(date -d "$last" +%s.%N)" -v n="$(date +%s.%N)" 'BEGIN { printf "%.1f\n", l + 30 - n }'
}
check_due_soon() {  # the next check is 7-11 s away
  local lead; lead=$(next_check_in)
  [[ -n $lead ]] && awk -v x="$lead" 'BEGIN { exit !(x >= 7 && x <= 11) }'
}
wait_for 45 "slurmctld's next time-limit check to be 7-11 s away" check_due_soon
"$rheosweep" submit --db "$db" --sweep limit --phi 0.8 --rate 1e-3 \
  --set n=256 --set run.strain_max=250 --set run.strain_transient_min=0.5 --set run.rel_error=1e-6 >/dev/null
limit_job=$(sql "SELECT j.id FROM jobs j JOIN sweep_jobs s ON s.job_id = j.id
                 JOIN sweeps w ON w.id = s.sweep_id WHERE w.name = 'limit'")
echo "part 3: after $((SECONDS - t0)) s waiting, the next time-limit check is in $(next_check_in) s;" \
     "submitting a 1-minute task for job ${limit_job:0:12}"
jid_limit=$(submit_workers 0 60 "--checkpoint-interval 0.5" --time=1 --signal=TERM@45)
array_jobs+=("$jid_limit")
limit_worker="slurm-${jid_limit}_0."
# events_of KIND TEXT: the job's events of KIND whose text holds TEXT, oldest
# first, as "seq|text". (A worker of part 2 that exited on idle may still be
# offered the job first: "worker unreachable at dispatch", an attempt spent.)
events_of() {
  sql "SELECT seq, text FROM events WHERE job_id = '$limit_job' AND kind = '$1'
       AND instr(text, '$2') > 0 ORDER BY seq"
}
released_by_limit() { [[ -n $(events_of release "released by worker $limit_worker") ]]; }
wait_for 40 "array task ${jid_limit}_0 to hand its job back on the time-limit signal" released_by_limit
# The job resumes on a second task, submitted now, without the short limit.
jid_rest=$(submit_workers 0 3 "--checkpoint-interval 0.5")
array_jobs+=("$jid_rest")
wait_for 30 "the time-limited task ${jid_limit}_0 to end" array_finished "$jid_limit" 1
limit_line=$(task_line "$jid_limit" 0)
echo "  task ${jid_limit}_0: $(grep -o 'JobState=[A-Z]* Partition=[^ ]* TimeLimit=[^ ]* StartTime=[^ ]* EndTime=[^ ]*' <<<"$limit_line")"
# It ended by its worker exiting (COMPLETED), inside its minute: not TIMEOUT.
[[ $limit_line == *JobState=COMPLETED* && $limit_line == *TimeLimit=1\ * ]] ||
  fail "array task ${jid_limit}_0 did not complete by itself under a 1-minute limit: $limit_line"
[[ $limit_line =~ StartTime=([^ ]+)\ EndTime=([^ ]+) ]] || fail "no start/end time: $limit_line"
task_start=$(date -d "${BASH_REMATCH[1]}" +%s)
task_end=$(date -d "${BASH_REMATCH[2]}" +%s)
(( task_end - task_start < 60 )) || fail "array task ${jid_limit}_0 ran $((task_end - task_start)) s, not less than its limit"
# The signal came from the controller's time-limit check (--signal), no one else.
grep -q "warning signal 15 to JobId=${jid_limit}_0" "$base/slurmctld.log" ||
  fail "slurmctld logged no warning signal to ${jid_limit}_0"
grep -h "warning signal 15 to JobId=${jid_limit}_0" "$base/slurmctld.log" | sed 's/^/  slurmctld: /'
out_limit=$base/out/w-${jid_limit}_0.out
grep -q 'stop requested; checkpointing and handing the job back' "$out_limit" ||
  fail "the worker of ${jid_limit}_0 did not say it checkpointed and handed its job back: $(tail -n 5 "$out_limit")"
# From the store: the time-limited task's attempt checkpointed at a strain
# > 0 and was released by its worker, before the task's limit.
IFS='|' read -r rel_seq rel_text < <(events_of release "released by worker $limit_worker" | head -n 1)
[[ $rel_text =~ ^attempt\ ([0-9]+): ]] || fail "unreadable release event: $rel_text"
limit_attempt=${BASH_REMATCH[1]}
rel_time=$(sql "SELECT time FROM events WHERE seq = $rel_seq")
awk -v r="$rel_time" -v s="$task_start" 'BEGIN { exit !(r < s + 60) }' ||
  fail "released at $rel_time, not before the task's limit ($((task_start + 60)))"
# ... and on the signal: within KillWait (10 s) after slurmctld sent it.
sig_time=$(date -d "$(grep -h "warning signal 15 to JobId=${jid_limit}_0" "$base/slurmctld.log" |
                      head -n 1 | sed -nE 's/^\[([^]]+)\].*/\1/p')" +%s.%N)
awk -v r="$rel_time" -v g="$sig_time" 'BEGIN { exit !(r >= g && r < g + 10) }' ||
  fail "released at $rel_time, not within 10 s after the warning signal at $sig_time"
ckpt=$(sql "SELECT text FROM events WHERE job_id = '$limit_job' AND kind = 'checkpoint' AND seq < $rel_seq
            ORDER BY seq DESC LIMIT 1")
[[ $ckpt =~ ^attempt\ $limit_attempt\ at\ strain\ ([0-9.e+-]+), ]] ||
  fail "no checkpoint of attempt $limit_attempt just before its release: $ckpt"
ckpt_strain=${BASH_REMATCH[1]}
awk -v s="$ckpt_strain" 'BEGIN { exit !(s > 0) }' || fail "the handed-back checkpoint is at strain $ckpt_strain"
echo "  released $(awk -v r="$rel_time" -v s="$task_start" -v g="$sig_time" \
  'BEGIN { printf "%.0f s after the task started, %.2f s after the signal", r - s, r - g }'): $rel_text"
echo "  last checkpoint before it: $ckpt"
# The job then finishes on the second task, at a later attempt, from that
# checkpoint, and its result is stored.
limit_done() { [[ $(count_done limit) -eq 1 ]]; }
wait_for 90 "job ${limit_job:0:12} to finish on task ${jid_rest}_0" limit_done
results_done limit 1 || fail "rheosweep results: sweep limit is not complete"
done_attempt=$(sql "SELECT attempt FROM results WHERE job_id = '$limit_job'")
resumed=$(events_of lease "attempt $done_attempt to " | cut -d'|' -f2-)
echo "  finished on attempt $done_attempt at $((SECONDS - t0)) s: $resumed"
(( done_attempt > limit_attempt )) || fail "finished on attempt $done_attempt, not after the time-limited attempt $limit_attempt"
[[ $resumed == "attempt $done_attempt to slurm-${jid_rest}_0."*" from checkpoint at strain $ckpt_strain" ]] ||
  fail "the finishing attempt was not task ${jid_rest}_0 resuming from the checkpoint at strain $ckpt_strain: $resumed"
wait_for 30 "task ${jid_rest}_0 to exit when idle" array_finished "$jid_rest" 1
[[ $(task_line "$jid_rest" 0) == *JobState=COMPLETED* ]] ||
  fail "array task ${jid_rest}_0 did not complete cleanly: $(task_line "$jid_rest" 0)"
echo "part 3: done in $((SECONDS - t0)) s"
kill -0 "$serve_pid" 2>/dev/null || fail "the scheduler died"
echo "PASS: Slurm array finished a sweep; a cancelled task's job, and a time-limited task's job, resumed elsewhere from their checkpoints"
