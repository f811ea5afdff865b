#pragma once
// The job runner: spec -> state -> step -> samples -> estimates -> result.
// It owns the run loop (preparation, transient detection, measurement,
// error-targeted stopping, blow-up handling) and talks to the outside world
// only through RunHooks, so the same code serves `rheosweep-worker run` and a
// worker connected to a scheduler.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/blob.h"
#include "common/job_spec.h"
#include "common/progress.h"
#include "common/result.h"
#include "worker/geometry/configuration.h"

namespace rheo {

struct RunHooks {
  // Called about every progress_interval_s of wall time (and at phase changes).
  std::function<void(const Progress&)> on_progress;
  double progress_interval_s = 1.0;
  // Called with a full checkpoint at wall-time intervals of at most
  // checkpoint_interval_s, shorter early in a session (checkpoint_pacing.h);
  // <= 0 disables. The blob restores bit-identically (runner_checkpoint.h).
  std::function<void(const Blob&, const Progress&)> on_checkpoint;
  double checkpoint_interval_s = 0.0;
  // Polled between steps; true makes the runner checkpoint (on_checkpoint) and
  // return a Result with status budget_exhausted and reason "interrupted".
  std::function<bool()> should_stop;
  // At the end of a job that asked for the "snapshot" group: its last
  // analysed configuration (write it with write_snapshot, microstructure.h).
  std::function<void(const Configuration&)> on_snapshot;
  // Engine threads, asked before every stretch of steps (so a caller can
  // give a running job more cores; the bits do not depend on it). Unset: 1.
  std::function<int()> threads;
  // At the end of a job that ended converged, planned_length or budget_exhausted (not
  // interrupted): its final configuration, positions, radii, velocities,
  // spins and strain, which the next job of a warm-start chain starts from
  // (docs/protocol.md `result.final_state`).
  std::function<void(const Configuration&)> on_final_state;
};
// on_checkpoint also receives the final state when a job ends converged,
// planned_length or budget_exhausted, so that it can be extended later (resume it with a job
// that differs only in `run`, sample_strain aside, or `observables`;
// runner_checkpoint.h).

// Runs one job to its end. `resume` is a checkpoint blob from an earlier run
// of the same job (or nullptr for a fresh start); it may have been taken at
// another numerics.dt, and is then continued at the job's dt (the dt rule,
// runner_checkpoint.h; note dt_change in the result). A blob that does not
// match the job otherwise or fails its checksum gives status invalid with the
// reason. Never throws for physics trouble: blow-up gives status unstable
// with the quantity, the strain, and the last good state passed to
// on_checkpoint (with that state's progress: its strain and steps).
// `start`, for a fresh start only (no `resume`), is the configuration to
// begin from instead of init.from_file or a random preparation (a warm
// start, docs/store.md); contact histories begin at zero. One that does not
// fit the job (another N, a bad box) gives status invalid with the reason.
Result run_job(const JobSpec& job, const RunHooks& hooks = {}, const Blob* resume = nullptr,
               const Configuration* start = nullptr);

}  // namespace rheo
