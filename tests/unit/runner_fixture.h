#pragma once
// Shared by the job-runner tests: a small, fast job (N = 64, rate 1e-2,
// dt 0.05: strain 5e-4 per step, a sample every 20 steps, should_stop polled
// every 50 steps; strain 2, an error target it cannot meet), the result
// without what is measured rather than computed, and an interrupted run.

#include <nlohmann/json.hpp>

#include "common/job_json.h"
#include "common/result_json.h"
#include "worker/run/job_runner.h"

namespace rheo::test {

inline JobSpec small_job() {
  return job_from_json(nlohmann::json::parse(R"({
    "phi": 0.80, "rate": 1e-2, "n": 64, "seed": 5,
    "run": {"strain_max": 2.0, "strain_transient_min": 0.5, "rel_error": 1e-4, "sample_strain": 0.01}
  })"));
}

// The result without what is measured rather than computed.
inline nlohmann::json comparable(const Result& r) {
  nlohmann::json j = result_to_json(r);
  j.erase("wall_s");
  j.erase("particle_steps_per_s");
  return j;
}

// Runs `job` from `resume`, asking it to stop at the k-th poll of
// should_stop, and returns the checkpoint it hands over.
inline Blob interrupted_at(const JobSpec& job, int k, const Blob* resume = nullptr, Result* out = nullptr) {
  Blob blob;
  int polls = 0;
  RunHooks hooks;
  hooks.should_stop = [&] { return ++polls >= k; };
  hooks.on_checkpoint = [&](const Blob& b, const Progress&) { blob = b; };
  const Result r = run_job(job, hooks, resume);
  if (out) *out = r;
  return blob;
}

}  // namespace rheo::test
