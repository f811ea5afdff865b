#pragma once
// The state a warm start hands over: the final configuration of the source
// job, read back from the final checkpoint the store keeps (the runner passes
// its final state to on_checkpoint when a job ends in a steady state), and
// written as the extended XYZ file the next job reads as init.from_file.
// Header-only so that both the scheduler and scheduler/bench/bench_warm_start
// use the same two steps.

#include <string>

#include "common/job_spec.h"
#include "worker/engine/simulation.h"
#include "worker/geometry/configuration.h"
#include "worker/io/xyz.h"
#include "worker/run/runner_checkpoint.h"

namespace rheo::warm_start {

// Throws std::runtime_error when the blob is not a checkpoint of source_job.
inline Configuration final_configuration(const JobSpec& source_job, const Blob& final_checkpoint) {
  const RunnerCheckpoint c = decode_checkpoint(source_job, final_checkpoint);
  return engine::Simulation::restore(source_job, c.engine).configuration();
}

// Positions, radii, peculiar velocities, spins and the accumulated strain go
// over; contact histories start at zero in the new job (from_configuration),
// which costs a short re-loading of the tangential springs.
inline void write_initial_state(const std::string& path, const Configuration& c) { io::write_xyz_file(path, c); }

}  // namespace rheo::warm_start
