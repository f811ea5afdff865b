#pragma once
// The inside of rheo::engine::Simulation, visible to the engine's own files,
// its tests and its benchmark (through Simulation::internals()); the runner
// and the analysis use only simulation.h.

#include "common/job_spec.h"
#include "worker/engine/integrator.h"
#include "worker/engine/neighbor_list.h"
#include "worker/engine/simulation.h"
#include "worker/engine/state.h"

namespace rheo::engine {

struct Simulation::Impl {
  JobSpec job;
  Dynamics dyn;
  State st;
  NeighborList nl;
  double slide_energy = 0.0;  // cumulative, MODEL.md "Coulomb"

  Impl(const JobSpec& j, State s);
};

// The engine parameters a job implies.
Dynamics dynamics_from_job(const JobSpec& job);

}  // namespace rheo::engine
