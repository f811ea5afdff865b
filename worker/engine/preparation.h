#pragma once
// Preparation (docs/model.md "Preparation"): random positions from the job's seed,
// then FIRE on the frictionless normal springs until the packing is
// relaxed. Same seed and parameters give the same bits.

#include <cstdint>
#include <random>

#include "common/job_spec.h"
#include "worker/engine/neighbor_list.h"
#include "worker/engine/state.h"

namespace rheo::engine {

// A uniform double in [0, 1) from the top 53 bits of a 64-bit draw; defined
// here because std::uniform_real_distribution's output is implementation
// defined and would tie the initial state to one standard library.
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Box side from phi = sum pi R_i^2 / L^2 with N/2 small and N/2 large disks.
double box_side(int n, double phi);

// N/2 small disks (ids 0 .. N/2-1) then N/2 large ones, uniform random
// positions, zero velocities and spins, strain 0, rate from the job.
State random_state(const JobSpec& job);

struct FireReport {
  int iterations = 0;
  double max_force = 0.0;
  double energy_per_particle = 0.0;
  double max_overlap = 0.0;
  bool converged = false;
};

// FIRE (Bitzek et al., PRL 97, 170201 (2006)) with unit masses and the
// semi-implicit Euler step of FIRE 2.0 (Guenole et al., Comput. Mater. Sci.
// 175, 109584 (2020)) on U = sum 0.5 k_n delta^2. Stops when max|F| < ftol or
// U/N < 1e-16 (below jamming the packing relaxes to zero overlap), or after
// max_steps. Leaves velocities at zero.
FireReport minimise_fire(State& s, NeighborList& nl, double kn, double ftol, int max_steps, int sort_interval);

}  // namespace rheo::engine
