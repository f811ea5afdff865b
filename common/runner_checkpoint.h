#pragma once
// The runner's checkpoint: everything a resumed job needs to continue as if
// it had never stopped (README.md "Promises": same result bits). It wraps the engine's
// own blob with the runner's counters and sampled series and the
// microstructure accumulator's state, in a versioned blob with a checksum
// (common/binary_io.h).
//
// A checkpoint belongs to one physical job: phi, rate, n, seed, model,
// numerics except dt, init and run.sample_strain must match the job it is
// resumed with. The rest of `run` and `observables` may differ, so that a
// finished job can be extended to a tighter error target or a longer budget
// from its final state.
//
// The dt rule: a checkpoint may be continued with a different numerics.dt
// (the scheduler's retry with dt halved, docs/protocol.md); everything else
// in the identity must match. The runner then goes on from the checkpointed
// state with the job's dt, and its bookkeeping stays right in strain
// (RunnerCounters below, docs/result.md "A change of dt on resume"). With the
// same dt a resumed run gives the bits of one never stopped.
//
// Version 3 adds the planned rule's end to the counters and is written only
// when a checkpoint holds one; every other checkpoint is written as version
// 2, read with no end planned, so binaries from before the planned rule
// still resume it. Version 1 checkpoints
// (counters in steps of one dt) are refused with the version in the reason.
//
// The format lives here, below the scheduler and the worker, so that the
// scheduler checks a checkpoint on receipt with the decoder a worker resumes
// from (scheduler/lease_checks.h) without linking the runner.

#include <cstdint>
#include <string>
#include <vector>

#include "common/blob.h"
#include "common/job_spec.h"
#include "common/scalar_series.h"

namespace rheo {

// The run's clock. Strain done = segment_strain + (steps - segment_step) *
// gdot * dt, with gdot read as 1 at rate 0 (strains are then times,
// docs/job.md). A "segment" is the stretch integrated at one dt; a resume
// with another dt starts a new one. Everything the stopping rule and the
// microstructure cadence use is counted in samples, which stay equally
// spaced in strain (sample_spacing) across a change of dt.
struct RunnerCounters {
  std::int64_t steps = 0;               // steps integrated, at every dt (what run.steps_max bounds)
  double dt = 0.0;                      // the dt of the steps since segment_step
  std::int64_t segment_step = 0;        // steps done when this dt began
  double segment_strain = 0.0;          // strain done when this dt began
  double sample_spacing = 0.0;          // strain between samples, fixed by the first dt
  std::int64_t next_sample_step = 0;    // the next sample is taken after this many steps
  std::int64_t samples_at_dt = 0;       // samples taken before this dt began (not in the steady part)
  std::int64_t dt_changes = 0;          // resumes at another dt so far
  std::int64_t next_analysis_sample = 0;  // microstructure at the first sample with index >= this
  double slide_energy_at_sample = 0.0;  // engine.slide_energy() at the last sample
  double time_at_sample = 0.0;          // engine.time() at the last sample
  double wall_s = 0.0;                  // wall time of earlier sessions (not part of the physics)
  // The planned rule's end (run.stopping "planned", common/stopping_rule.h):
  // the series length the run ends at, and the run.rel_error it was planned
  // for; 0 and 0 while none is fixed. A resume with another target drops it.
  std::int64_t plan_samples = 0;
  double plan_rel_error = 0.0;
};

struct RunnerCheckpoint {
  RunnerCounters counters;
  ScalarSeries series;
  Blob engine;  // engine::Simulation::save()
  Blob micro;   // MicrostructureAccumulator::save() in its own blob
};

// The identity of a job's physics, as compared on resume (numerics.dt left
// out: the dt rule above).
std::string physics_identity(const JobSpec& job);

Blob encode_checkpoint(const JobSpec& job, const RunnerCheckpoint& c);
// Throws std::runtime_error with a one-line reason on a corrupt blob, a
// version it does not know, or a blob from another job (naming the first
// field that differs).
RunnerCheckpoint decode_checkpoint(const JobSpec& job, const Blob& blob);

}  // namespace rheo
