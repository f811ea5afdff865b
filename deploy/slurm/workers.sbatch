#!/bin/bash
# A job array of rheosweep workers that dial a running scheduler
# (`rheosweep serve`). Each array task starts one worker per allocated Slurm
# task (srun), so `--ntasks=K` gives K workers per array task.
#
#   RHEO_ENDPOINT=tcp://login1:5555 \
#   RHEO_SERVER_KEY=/path/server.pub RHEO_KEY=/path/worker \
#   sbatch --array=0-15 deploy/slurm/workers.sbatch
#
# Parameters (environment, passed with sbatch's default --export=ALL, or
# explicitly: sbatch --export=ALL,RHEO_ENDPOINT=...):
#   RHEO_ENDPOINT     scheduler endpoint, required (tcp://HOST:PORT or ipc://PATH)
#   RHEO_SERVER_KEY   scheduler's CURVE public key file (PREFIX.pub) (required for a non-loopback tcp endpoint)
#   RHEO_KEY          this worker's CURVE secret key file (PREFIX.key from `rheosweep keygen --out PREFIX`)
#   RHEO_IDLE_EXIT    seconds with an empty queue before a worker exits (default 300)
#   RHEO_WORKER       worker binary (default: rheosweep-worker on PATH)
#   RHEO_WORKER_ARGS  further worker options, appended as they are
#
# Time limit: --signal=TERM@120 makes Slurm send SIGTERM to the workers 120 s
# before the limit; a worker then checkpoints, hands its job back to the
# scheduler and exits, and another worker resumes the job from that
# checkpoint. scancel sends SIGTERM too (SIGKILL only KillWait seconds later).
# slurmctld looks at limits every 30 s and signals at the first look within
# 120 + 30 s of the limit: 120-150 s before it (Slurm 22.05; man sbatch: "up
# to 60 seconds earlier").
# tests/slurm/slurm_sweep.sh (part 3) runs this: a task under `--time=1
# --signal=TERM@45` handed its job back mid-job, 0.03 s after the signal, and
# a second task finished the job from that checkpoint.
#SBATCH --job-name=rheosweep-workers
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --signal=TERM@120
#SBATCH --output=rheosweep-workers-%A_%a.out
set -euo pipefail

: "${RHEO_ENDPOINT:?set RHEO_ENDPOINT to the scheduler endpoint, e.g. tcp://login1:5555}"
worker=${RHEO_WORKER:-rheosweep-worker}
args=(--connect "$RHEO_ENDPOINT" --idle-exit "${RHEO_IDLE_EXIT:-300}")
[[ -n "${RHEO_SERVER_KEY:-}" ]] && args+=(--server-key "$RHEO_SERVER_KEY")
[[ -n "${RHEO_KEY:-}" ]] && args+=(--key "$RHEO_KEY")
# Word splitting of the extra options is intended.
# shellcheck disable=SC2206
[[ -n "${RHEO_WORKER_ARGS:-}" ]] && args+=(${RHEO_WORKER_ARGS})

echo "rheosweep-workers: array task ${SLURM_ARRAY_JOB_ID:-?}_${SLURM_ARRAY_TASK_ID:-?}" \
     "on $(hostname -s), ${SLURM_NTASKS:-1} worker(s) -> $RHEO_ENDPOINT"
# srun forwards the time-limit SIGTERM and scancel's to every worker; --kill-
# on-bad-exit=0 keeps the other workers running when one exits non-zero.
# Each worker is named after its array task and rank, so the scheduler's log
# and `rheosweep status` say which Slurm task holds which job.
exec srun --kill-on-bad-exit=0 --cpus-per-task="${SLURM_CPUS_PER_TASK:-1}" \
  bash -c 'exec "$0" --worker-id "slurm-${SLURM_ARRAY_JOB_ID:-$SLURM_JOB_ID}_${SLURM_ARRAY_TASK_ID:-0}.${SLURM_PROCID:-0}@$(hostname -s)" "$@"' \
  "$worker" "${args[@]}"
