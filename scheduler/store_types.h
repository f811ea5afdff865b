#pragma once
// The store's plain data (docs/store.md): the job states, the answers of
// its state changes, and the rows its reads return. No SQL, no behaviour
// beyond the state names; scheduler/store.h is the API that uses them.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/blob.h"

namespace rheo {

enum class JobState { queued, running, done, failed, cancelled };
inline constexpr JobState kAllJobStates[] = {JobState::queued, JobState::running, JobState::done, JobState::failed,
                                             JobState::cancelled};
const char* to_string(JobState s);
// Throws StoreError naming the allowed states.
JobState job_state_from_string(const std::string& s);

// The answer to a state change that may be refused: accepted or not, and why
// (for the log line). A refusal has changed nothing.
struct Verdict {
  bool accepted = false;
  std::string reason;  // empty when accepted; "duplicate" for an idempotent repeat
  explicit operator bool() const { return accepted; }
  static Verdict ok(std::string why = {}) { return {true, std::move(why)}; }
  static Verdict refused(std::string why) { return {false, std::move(why)}; }
};

// Progress of a running job, as its worker last reported it.
struct JobProgress {
  std::string phase;           // preparing | transient | measuring | done ("" before the first report)
  double strain = 0.0;         // strain done
  double strain_target = 0.0;  // job.run.strain_max
  double rel_error = -1.0;     // current relative stderr of sigma; < 0 while unknown
  std::int64_t steps = 0;
  double particle_steps_per_s = 0.0;  // the worker's speed on this job so far; 0 while unknown
};

struct SubmitCounts {
  int added = 0;     // new jobs
  int existing = 0;  // already in the store (now also linked to this sweep)
};

// What lease_next hands the broker.
struct Lease {
  std::string job_id;
  nlohmann::json spec;        // canonical full job (job_to_json), as the worker runs it
  std::int64_t attempt = 0;   // the new lease epoch; every message about this lease carries it
  double deadline = 0.0;      // lease expires at this clock time unless renewed
  std::optional<Blob> checkpoint;  // latest checkpoint, from any earlier attempt
  double checkpoint_strain = 0.0;
  bool warm_start = false;    // a sweep the job belongs to asked for warm starts
};

// Who may act on a job's latest lease (bind_lease; docs/protocol.md, "Who
// may act on a lease").
struct LeaseBinding {
  std::int64_t attempt = 0;  // the lease it was written for
  std::string token;         // the lease token handed out with the job
  std::string peer_key;      // CURVE public key (Z85) of the taker; "" in plain text
  std::string spec;          // the spec as sent, canonical JSON text
};

// A queued job as lease_next offers it to the caller's hold-back test and
// pick, read with the facts they need in one query (scheduler/store_lease.cpp).
struct QueuedJob {
  std::string job_id;
  nlohmann::json spec;        // canonical full job, as stored
  bool warm_start = false;    // a sweep the job belongs to asked for warm starts
  bool has_checkpoint = false;
  bool has_warm_start = false;  // its warm start is recorded (record_warm_start)
  std::int64_t attempt = 0;     // as read: lease_next leases the job only if it is still queued at this attempt
  // The nearest queued or running job of its warm-start chain at a higher
  // rate (same phi and warm_start::chain_fields(), scheduler/warm_start.h),
  // "" when there is none: the job a warm start would wait for.
  std::string unfinished_above;
};

// Whether lease_next should pass over a queued job for now (it stays queued).
// Called in lease_next's read snapshot, outside any write transaction: it
// may use the store's read-only queries (they see the same snapshot),
// except status(), and must not write.
using HoldBack = std::function<bool(const QueuedJob&)>;
// Which of the jobs lease_next may take (the queued, not held jobs of the
// oldest sweep that has any, in the index order below) it takes: an index
// into the list. Same rules as HoldBack. Without one, the first.
using QueuePick = std::function<std::size_t(const std::vector<QueuedJob>&)>;

// A job's latest checkpoint: the attempt that wrote it, its strain, the blob.
struct StoredCheckpoint {
  std::int64_t attempt = 0;
  double strain = 0.0;
  Blob blob;
};

// A warm-started job's start, fixed at its first lease (record_warm_start;
// docs/store.md "Warm start").
struct WarmStartRecord {
  std::string source_id;
  // The source's final state (extended XYZ text) as it was when the start
  // was chosen; unset for a start an older scheduler chose (legacy_path).
  std::optional<std::string> xyz;
  std::string legacy_path;  // that older start's XYZ file, named in init.from_file; "" otherwise
};

// A job's dt-halved retry (retry(); scheduler/lease_policy.h).
struct RetryRecord {
  std::int64_t unstable_attempt = 0;  // the attempt that blew up
  std::string text;                   // "unstable at attempt N (REASON); retried once ..."
};

// A job of one packing fraction, for chain look-ups (jobs_above).
struct PhiJob {
  std::string job_id;
  double rate = 0.0;
  JobState state = JobState::queued;
  nlohmann::json spec;
};

// One job as the queries see it.
struct JobRow {
  std::string id;
  std::string sweep;  // the first sweep that submitted it
  double phi = 0.0, rate = 0.0;
  JobState state = JobState::queued;
  std::int64_t attempt = 0;
  std::string worker;           // "" unless running
  double lease_deadline = 0.0;  // 0 unless running
  JobProgress progress;
  std::string reason;           // why it failed or was cancelled
  double created = 0.0, updated = 0.0;
};

// A re-queued job (expire_leases, resume).
struct Requeued {
  std::string job_id;
  std::int64_t attempt = 0;   // the attempt whose lease ended
  std::string worker;         // who held it
  bool has_checkpoint = false;
};

struct Event {
  std::int64_t seq = 0;
  double time = 0.0;
  std::string job_id;  // "" for store-wide events
  std::string kind;    // submit, lease, renew-refused, checkpoint, complete, fail, expire, ...
  std::string text;
};

// `rheosweep status`: aggregate counts plus the running jobs, never a scan
// that grows with the number of finished jobs beyond an index count.
struct StatusReport {
  std::map<JobState, std::int64_t> counts;  // every state present, zero or not
  std::vector<JobRow> running;               // at most `running_limit` rows
  std::int64_t running_total = 0;
  // Throughput from completions in the window [now - window_s, now]:
  double window_s = 0.0;
  std::int64_t completed_in_window = 0;
  // (completions - 1) / (last - first completion time) in the window; 0 when
  // fewer than 2 completions (not enough to measure a rate).
  double jobs_per_hour = 0.0;
  // (queued + running) / throughput; none without a measured rate or when
  // nothing is running (the queue is not moving); 0 when nothing is left.
  std::optional<double> eta_s;
  std::optional<double> last_completion;  // clock time of the latest result in the window
  double now = 0.0;
};

// One job for `rheosweep results`: the job, and its result's headline
// observables (kept as columns; the list is headline_observables() in
// sqlite_schema.h) when it has a result.
struct ResultRow {
  std::string job_id, sweep;
  double phi = 0.0, rate = 0.0;
  JobState state = JobState::queued;
  std::int64_t attempt = 0;
  std::string reason;
  bool has_result = false;
  // From the result (has_result):
  std::string status;  // converged | planned_length | budget_exhausted | unstable | invalid
  double strain = 0.0, wall_s = 0.0;
  std::int64_t steps = 0;
  bool target_met = false;
  std::map<std::string, std::pair<double, double>> observables;  // NAME -> (mean, stderr), headline only
  std::string spec_json;    // the job as stored (full, defaults filled in)
  std::string result_json;  // the whole result ("" without one): every observable, n_eff, provenance
};

struct ResultFilter {
  std::optional<std::string> sweep;
  std::optional<double> phi;     // matched to 1e-9 relative
  std::optional<double> rate;    // matched to 1e-9 relative
  std::optional<JobState> state;
};

// A queued or running job with its spec, for the cost model's plan and ETA.
struct UnfinishedJob {
  std::string job_id;
  JobState state = JobState::queued;
  nlohmann::json spec;     // canonical full job, as stored
  bool warm_start = false; // a sweep of it is warm-started
  JobProgress progress;    // as last reported (running jobs)
};

}  // namespace rheo
