#pragma once
// Helpers shared by the engine's tests: small jobs and random sheared states.

#include <random>

#include "common/job_spec.h"
#include "tests/oracles/reference_forces.h"
#include "worker/engine/contact_law.h"
#include "worker/engine/preparation.h"
#include "worker/engine/state.h"

namespace rheo::engine::testing {

using namespace rheo::oracles;

// The engine's contact parameters as the oracles (tests/oracles/) take them.
inline ContactModel oracle_model(const ContactParams& p) { return {p.kn, p.kt, p.gamma_n, p.mu}; }

inline JobSpec small_job(int n, double phi, double rate) {
  JobSpec job;
  job.n = n;
  job.phi = phi;
  job.rate = rate;
  return job;
}

// Random positions (no minimisation: overlaps of all sizes), random peculiar
// velocities and spins, at the given accumulated strain. Every part of the box
// is filled, so many pairs straddle the Lees-Edwards boundary.
inline State random_sheared_state(int n, double phi, double rate, double strain, std::uint64_t seed) {
  JobSpec job = small_job(n, phi, rate);
  job.seed = seed;
  State s = random_state(job);
  s.strain = strain;
  std::mt19937_64 rng(seed + 1000);
  for (int i = 0; i < n; ++i) {
    s.ux[i] = 0.1 * (uniform01(rng) - 0.5);
    s.uy[i] = 0.1 * (uniform01(rng) - 0.5);
    s.omega[i] = 0.1 * (uniform01(rng) - 0.5);
  }
  return s;
}

}  // namespace rheo::engine::testing
