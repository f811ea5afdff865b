#include "scheduler/warm_start.h"

namespace rheo::warm_start {

bool same_chain(const JobSpec& a, const JobSpec& b) {
  // Exact comparisons on purpose: jobs of one sweep come from the same grid
  // text, and a state at phi = 0.79 is no start for phi = 0.7900001's box.
  return a.phi == b.phi && a.n == b.n && a.seed == b.seed && a.model.mu == b.model.mu &&
         a.model.kn == b.model.kn && a.model.kt == b.model.kt &&
         a.model.gamma_n == b.model.gamma_n && a.model.zeta == b.model.zeta;
}

namespace {

bool usable_source(const StoredJob& s) {
  return s.finished && s.has_final_state &&
         (s.status == Status::converged || s.status == Status::budget_exhausted);
}

}  // namespace

std::optional<std::size_t> pick_source(const JobSpec& job, const std::vector<StoredJob>& jobs) {
  std::optional<std::size_t> best;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    const StoredJob& s = jobs[k];
    if (!usable_source(s) || !same_chain(s.job, job) || !(s.job.rate > job.rate)) continue;
    if (!best) {
      best = k;
      continue;
    }
    const StoredJob& b = jobs[*best];
    if (s.job.rate < b.job.rate || (s.job.rate == b.job.rate && s.job_id < b.job_id)) best = k;
  }
  return best;
}

bool waits_for_source(const JobSpec& job, const std::vector<StoredJob>& jobs) {
  for (const StoredJob& s : jobs)
    if (!s.finished && same_chain(s.job, job) && s.job.rate > job.rate) return true;
  return false;
}

JobSpec with_initial_state(JobSpec job, const std::string& xyz_path) {
  job.init.from_file = xyz_path;
  return job;
}

}  // namespace rheo::warm_start
