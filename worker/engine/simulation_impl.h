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
  // Execution settings (threads, kernel path) and the step's scratch: not
  // part of the trajectory, so neither saved nor compared on restore.
  Execution exec;
  StepScratch scratch;
  double slide_energy = 0.0;  // cumulative, docs/model.md "Coulomb"

  // The running energy audit (health.cpp): every kAuditInterval steps the
  // boundary work sigma gdot L^2 and the drag and dashpot dissipation are
  // sampled and integrated over the interval (rectangle rule), the sliding
  // dissipation is taken from slide_energy, and the stored energy is read.
  struct EnergyAudit {
    std::int64_t samples = 0;
    double work = 0.0, dissipation = 0.0;  // integrals since the first sample
    double stored_first = 0.0, stored_last = 0.0;
    double slide_last = 0.0, time_last = 0.0;
  } audit;
  static constexpr std::int64_t kAuditInterval = 100;
  // What the audit reads: measure()'s pyx, gamma_visc and gamma_dashpot and
  // stored_energy(), the same sums term by term in the same order (so the
  // same bits), from one pass over the particles and one over the contacts
  // instead of their four and three (measurement.cpp).
  struct AuditTerms {
    double pyx = 0.0, gamma_visc = 0.0, gamma_dashpot = 0.0, stored = 0.0;
  };
  AuditTerms audit_terms() const;
  // measure()'s per-particle contact count, kept so that measuring
  // allocates nothing once warmed up.
  mutable std::vector<int> degree_scratch;
  void audit_energy();

  Impl(const JobSpec& j, State s);
};

// The engine parameters a job implies.
Dynamics dynamics_from_job(const JobSpec& job);

}  // namespace rheo::engine
