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
// spec says numerics.retry_halve_dt: then it is retried once with dt halved.
// The retry is recorded on the job (Store::retry: columns jobs.retry_attempt
// and retry_text, and an event of kind kRetryEvent) in the transaction that
// re-queues it, and the final result carries notes.retry saying so. It starts
// from the job's latest checkpoint, the one stored before the unstable
// result: the runner hands over its last good state just before reporting a
// blow-up, and a checkpoint may be continued with another dt
// (common/runner_checkpoint.h, the dt rule). Without a checkpoint it
// starts from the preparation.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "common/protocol.h"
#include "scheduler/schedule.h"

namespace rheo {

class Store;

struct LeasePolicy {
  double lease_s = protocol::kDefaultLeaseSeconds;
  std::chrono::milliseconds expiry_sweep_interval{1000};
  // With workers waiting and nothing found, look at the queue again after
  // this long: a submit by another process is dispatched within a second.
  std::chrono::milliseconds queue_poll_interval{250};
  // Which queued job goes first within a sweep (scheduler/schedule.h):
  // lpt, longest predicted first after one early point per phi
  // (scheduler/lease_order.h), or rate, the queue index's own order.
  schedule::Order order = schedule::Order::lpt;
};

inline constexpr const char* kRetryEvent = "retry-halve-dt";  // as Store::retry logs it

// An invalid result from the lease holder (it fails schemas/result.schema.json,
// its echo is not the leased spec, or its fields contradict each other,
// scheduler/lease_checks.h) is answered with a nack and makes the job leave
// `running`: it is recorded as an event of this kind and released for
// another attempt (with its checkpoint), and the kMaxInvalidResults-th
// invalid result of a job fails it for good with the validation reason.
inline constexpr const char* kInvalidResultEvent = "invalid-result";
inline constexpr int kMaxInvalidResults = 3;

// Whether a result JSON for a job is to be retried rather than stored:
// unstable, the spec asks for it, and it was not retried before.
bool should_retry_halved_dt(const nlohmann::json& result, bool already_retried);

// "unstable at attempt N (REASON); retried once with dt halved from the
// checkpoint at strain X" (the strain of the job's latest checkpoint), or
// "... from the preparation" when it has none.
std::string retry_event_text(std::int64_t unstable_attempt, const std::string& reason,
                             std::optional<double> checkpoint_strain);

// The spec a retried job runs with: numerics.dt halved. retry_halve_dt stays
// set; the job's recorded retry (Store::retry_of) keeps a second blow-up
// from being retried again.
nlohmann::json halved_dt_spec(const nlohmann::json& spec);

// Whether a canonical spec asks for the retry.
bool wants_retry(const nlohmann::json& spec);

}  // namespace rheo
