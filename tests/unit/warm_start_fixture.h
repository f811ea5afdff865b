#pragma once
// Shared by the warm-start tests: a job of one phi chain (same phi, N, seed
// and model; only the rate differs), short enough to run for real in a unit
// test (N = 36, strain 0.3, an error target it cannot meet, so it ends
// budget_exhausted with a final state).

#include "common/job_spec.h"

namespace rheo::test {

inline JobSpec chain_job(double rate) {
  JobSpec j;
  j.phi = 0.80;
  j.rate = rate;
  j.n = 36;
  j.seed = 3;
  j.run.strain_max = 0.3;
  j.run.strain_transient_min = 0.1;
  j.run.rel_error = 1e-9;
  j.observables = {"flow"};
  return j;
}

}  // namespace rheo::test
