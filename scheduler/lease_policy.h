#pragma once
// The scheduler's policy on leases and retries; the broker asks, the store
// does (scheduler/store.h keeps policy out of SQL).
//
// Leases: a job handed out is leased for lease_s; every heartbeat and every
// checkpoint from its worker renews the lease to now + lease_s. Once a second
// the broker sweeps expired leases back into the queue (Store::expire_leases),
// so a job whose worker died is re-leased at most lease_s + 1 s after the last
// sign of life, and resumes from its latest checkpoint.
//
// Retry: a job that blows up (result status "unstable") is final, unless its
// spec says numerics.retry_halve_dt: then it is retried once, from its latest
// checkpoint (the runner sends the last good state), with dt halved. The retry
// is recorded in the event log (kind kRetryEvent) before the job is re-queued,
// and the final result carries notes.retry saying so.

#include <chrono>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "common/protocol.h"

namespace rheo {

class Store;

struct LeasePolicy {
  double lease_s = protocol::kDefaultLeaseSeconds;
  std::chrono::milliseconds expiry_sweep_interval{1000};
  // With workers waiting and nothing found, look at the queue again after
  // this long: a submit by another process is dispatched within a second.
  std::chrono::milliseconds queue_poll_interval{250};
};

inline constexpr const char* kRetryEvent = "retry-halve-dt";

// Whether a result JSON for a job is to be retried rather than stored:
// unstable, the spec asks for it, and it was not retried before.
bool should_retry_halved_dt(const nlohmann::json& result, bool already_retried);

// The event text of the job's earlier retry, if any. Scans the event log,
// which is only done for jobs whose spec asks for retries.
std::optional<std::string> retry_record(const Store& store, const std::string& job_id);

// The spec a retried job runs with: numerics.dt halved. retry_halve_dt stays
// set (it marks the job for retry_record); the event record keeps a second
// blow-up from being retried again.
nlohmann::json halved_dt_spec(const nlohmann::json& spec);

// Whether a canonical spec asks for the retry.
bool wants_retry(const nlohmann::json& spec);

}  // namespace rheo
