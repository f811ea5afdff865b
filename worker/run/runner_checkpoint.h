#pragma once
// The runner's checkpoint: everything a resumed job needs to continue as if
// it had never stopped (PRODUCT.md: same result bits). It wraps the engine's
// own blob with the runner's counters and sampled series and the
// microstructure accumulator's state, in a versioned blob with a checksum
// (common/binary_io.h).
//
// A checkpoint belongs to one physical job: phi, rate, n, seed, model,
// numerics, init and run.sample_strain must match the job it is resumed
// with. The rest of `run` and `observables` may differ, so that a finished
// job can be extended to a tighter error target or a longer budget from its
// final state.

#include <cstdint>
#include <string>
#include <vector>

#include "common/job_spec.h"
#include "worker/run/job_runner.h"
#include "worker/run/scalar_series.h"

namespace rheo {

struct RunnerCounters {
  std::int64_t steps = 0;               // shear steps done
  double slide_energy_at_sample = 0.0;  // engine.slide_energy() at the last sample
  std::int64_t next_analysis_step = 0;  // next microstructure sample at or after this step
  double wall_s = 0.0;                  // wall time of earlier sessions (not part of the physics)
};

struct RunnerCheckpoint {
  RunnerCounters counters;
  ScalarSeries series;
  Blob engine;  // engine::Simulation::save()
  Blob micro;   // MicrostructureAccumulator::save() in its own blob
};

// The identity of a job's physics, as compared on resume.
std::string physics_identity(const JobSpec& job);

Blob encode_checkpoint(const JobSpec& job, const RunnerCheckpoint& c);
// Throws std::runtime_error with a one-line reason on a corrupt blob, a
// version it does not know, or a blob from another job.
RunnerCheckpoint decode_checkpoint(const JobSpec& job, const Blob& blob);

}  // namespace rheo
