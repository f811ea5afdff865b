#pragma once
// Warm start (docs/store.md "Warm start"): a sweep
// may start a job from the final state of a finished job of the same chain
// (same phi, N, seed and model) at the next higher shear rate, so the job
// skips most of the transient that a random preparation at low rate needs.
//
// This header is the policy only (header-only, so benchmarks use it too): given what the store knows, which finished
// job is the source, and whether a job should wait for one. It knows nothing
// of SQLite or ZeroMQ; the broker asks it at dispatch time and hands the
// source's final configuration (the extended XYZ text its worker sent with
// the result) to the next worker in the job message's warm_start
// (scheduler/warm_start_dispatch.h, docs/protocol.md).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "common/job_spec.h"
#include "common/result.h"

namespace rheo::warm_start {

// A job as the store knows it, for the warm-start policy.
struct StoredJob {
  std::string job_id;
  JobSpec job;
  // Will not run again as things stand: done or failed (a final result, any
  // status), or cancelled. Only queued and running jobs are unfinished.
  bool finished = false;
  Status status = Status::invalid;  // meaningful when finished
  bool has_final_state = false;  // the store holds its final configuration
};

// True when a's final state is a physically sensible start for b: the same
// packing (phi, N) under the same contact law (model) from the same seed, so a
// chain of rates is one sample history. Rate, run budgets, numerics and
// observables may differ: they do not change what the state is.
bool same_chain(const JobSpec& a, const JobSpec& b);

// The spec fields same_chain compares besides phi, as JSON paths into a
// canonical job: what the store's queue read matches on when it looks for
// the unfinished job a queued one waits for (QueuedJob::unfinished_above,
// scheduler/store_lease.cpp). tests/unit/test_warm_start.cpp checks that the
// two agree field by field.
inline const std::vector<std::string>& chain_fields() {
  static const std::vector<std::string> fields = {"n", "seed", "model.mu", "model.kn", "model.kt", "model.gamma_n",
                                                  "model.zeta"};
  return fields;
}

// The source for `job`: among finished jobs of its chain that ended in a
// steady state (converged, planned_length or budget_exhausted) with a stored final state, the
// one with the lowest rate strictly above job.rate (the nearest neighbour on
// the high-rate side, whose structure is closest). Ties go to the smallest
// job_id, so the choice does not depend on the store's row order. Returns the
// index into `jobs`, or nullopt for a cold start.
std::optional<std::size_t> pick_source(const JobSpec& job, const std::vector<StoredJob>& jobs);

// Chains run from high to low rate: `job` should wait while a job of its
// chain at a higher rate is not finished yet (queued or running), because that
// job will be its source. A higher-rate job that failed (unstable, invalid)
// is finished and does not hold anyone back: pick_source then skips it.
bool waits_for_source(const JobSpec& job, const std::vector<StoredJob>& jobs);

// ---- definitions ---------------------------------------------------------


inline bool same_chain(const JobSpec& a, const JobSpec& b) {
  // Exact comparisons on purpose: jobs of one sweep come from the same grid
  // text, and a state at phi = 0.79 is no start for phi = 0.7900001's box.
  return a.phi == b.phi && a.n == b.n && a.seed == b.seed && a.model.mu == b.model.mu &&
         a.model.kn == b.model.kn && a.model.kt == b.model.kt &&
         a.model.gamma_n == b.model.gamma_n && a.model.zeta == b.model.zeta;
}

namespace detail {

inline bool usable_source(const StoredJob& s) {
  return s.finished && s.has_final_state &&
         finished_run(s.status);
}

}  // namespace detail

inline std::optional<std::size_t> pick_source(const JobSpec& job, const std::vector<StoredJob>& jobs) {
  std::optional<std::size_t> best;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    const StoredJob& s = jobs[k];
    if (!detail::usable_source(s) || !same_chain(s.job, job) || !(s.job.rate > job.rate)) continue;
    if (!best) {
      best = k;
      continue;
    }
    const StoredJob& b = jobs[*best];
    if (s.job.rate < b.job.rate || (s.job.rate == b.job.rate && s.job_id < b.job_id)) best = k;
  }
  return best;
}

inline bool waits_for_source(const JobSpec& job, const std::vector<StoredJob>& jobs) {
  for (const StoredJob& s : jobs)
    if (!s.finished && same_chain(s.job, job) && s.job.rate > job.rate) return true;
  return false;
}

}  // namespace rheo::warm_start
