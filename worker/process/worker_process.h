#pragma once
// The worker process: `rheosweep-worker --connect ENDPOINT`. A DEALER that
// dials the scheduler, says hello, asks for jobs, and runs each with
// rheo::run_job on a job thread while the socket thread keeps the
// conversation going (heartbeats with progress, checkpoints, the result).
//
// Reliability (docs/protocol.md, Paranoid Pirate):
// - The scheduler silent for kLiveness heartbeats: close the socket, wait
//   (1 s doubling to 32 s), dial again with a fresh socket and re-hello. The
//   job keeps running meanwhile.
// - Checkpoints, the result, a failure and a release go out in order through
//   an outbox; the head is resent every kResendInterval (and at once after a
//   reconnect) until acked, so a result survives scheduler restarts. With a
//   spool directory the pending result is also written to a file, so that it
//   survives the worker being restarted before delivery.
// - nack or cancel for the running job: stop it and discard its output.
// - Stop request (SIGTERM, SIGINT): the running job checkpoints, the
//   checkpoint is delivered, the job is handed back ("released"), then exit.
// - idle_exit_s: exit after waiting that long with no job to run.
// - The lease token of the job (docs/protocol.md) is echoed in every message
//   about it, so a result survives a reconnect or a scheduler restart.
// - nack of hello (unsupported protocol version): log the versions the
//   scheduler speaks and exit with code 3.
// - The spool is best effort: a write that fails (disk full) is logged and
//   the result is still delivered from memory.

#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "common/result.h"
#include "common/stop_signals.h"
#include "worker/run/job_runner.h"

namespace rheo {

struct WorkerOptions {
  std::string endpoint;
  std::string worker_id;               // empty: host-pid-random
  double checkpoint_interval_s = 60.0;  // wall time between checkpoints
  double progress_interval_s = 1.0;
  std::optional<double> idle_exit_s;   // exit after this long with no job
  std::string server_key_file;         // CURVE: the scheduler's public key (PREFIX.pub)
  std::string key_file;                // CURVE: this worker's secret key (PREFIX.key)
  std::string spool_dir;               // optional: pending results survive a worker restart
  std::string snapshot_dir;            // optional: a job asking for "snapshot" writes DIR/JOB_ID.snapshot.{xyz,contacts.dat,png,svg}
  double shutdown_grace_s = 10.0;      // on stop, wait at most this long for acks
  // Exit (code 1) once the scheduler has sent nothing, heartbeats included,
  // for this long, across reconnects: a worker whose scheduler is gone for
  // good does not retry for ever.
  std::optional<double> silence_exit_s;
  // > 0: the process that spawned this worker (`rheosweep run`). Its death
  // sends this worker SIGTERM (PR_SET_PDEATHSIG), and the worker, seeing
  // getppid() change, exits at once with code 1: the broker died with it.
  int parent_pid = 0;
  int threads = 1;                     // engine threads per job (--threads), reported as hello's cores
};
constexpr int kMaxEngineThreads = 1024;  // as engine::Simulation::kMaxThreads

// The job runner, a seam for tests; run_job by default (resume, warm start).
using JobExecutor = std::function<Result(const JobSpec&, const RunHooks&, const Blob*, const Configuration*)>;

// Runs until stop (then hands back a running job) or idle exit.
// Returns the process exit code: 0 on a clean exit, 1 when the scheduler
// stayed silent past silence_exit_s, the parent died before the start, or an
// unexpected error ended the worker (logged), 2 on bad options (with a
// one-line reason logged), 3 when the scheduler speaks another protocol
// version.
int run_worker(const WorkerOptions& options, const std::atomic<bool>& stop, JobExecutor executor = run_job);

// `rheosweep-worker --connect ENDPOINT ...`: installs the stop signals, logs
// to stderr and runs the worker with rheo::run_job.
int connect_command(const WorkerOptions& options);

}  // namespace rheo
