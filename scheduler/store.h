#pragma once
// The store: the scheduler's memory, one SQLite file (docs/store.md).
//
// It offers atomic operations and nothing else: every method that changes
// state runs in one short BEGIN IMMEDIATE transaction and has committed before
// it returns, so whatever the broker acknowledges after a call is on disk.
// When to call what (lease length, retries, who gets which job) is the
// broker's policy, not the store's. The one ordering the store does own is the
// queue order lease_next() follows, because it is an index:
//   older sweeps first (the first sweep that submitted the job), then higher
//   rates first (they reach a strain target sooner and give early results),
//   then lower phi, then job id.
//
// Attempts: every lease increments jobs.attempt (the lease epoch). A renew,
// checkpoint, complete, fail or release carrying another attempt, or for a
// job that is not running, is stale and refused with nothing changed.
//
// Time comes from a Clock (seconds since the Unix epoch, as a double) so that
// tests move time by hand instead of sleeping.
//
// A Store is one connection: use one per thread. Several processes may open
// the same file (WAL mode, busy timeout 5 s).

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/blob.h"
#include "common/job_spec.h"
#include "scheduler/store_error.h"

namespace rheo {

namespace cost {
struct Observation;  // scheduler/cost_model.h
}

// ---- time seam -------------------------------------------------------------

class Clock {
 public:
  virtual ~Clock() = default;
  virtual double now() const = 0;  // seconds since the Unix epoch
};

class SystemClock : public Clock {
 public:
  double now() const override;
};

// A clock that only moves when told to (tests).
class ManualClock : public Clock {
 public:
  explicit ManualClock(double t = 1.0e9) : t_(t) {}
  double now() const override { return t_; }
  void set(double t) { t_ = t; }
  void advance(double dt) { t_ += dt; }

 private:
  double t_;
};

// ---- plain data --------------------------------------------------------------

enum class JobState { queued, running, done, failed, cancelled };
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

// A queued job as lease_next offers it to the caller's hold-back test.
struct QueuedJob {
  std::string job_id;
  nlohmann::json spec;        // canonical full job, as stored
  bool warm_start = false;    // a sweep the job belongs to asked for warm starts
  bool has_checkpoint = false;
  bool has_warm_start = false;  // its warm start is recorded (record_warm_start)
};

// Whether lease_next should pass over a queued job for now (it stays queued).
// Called inside lease_next's transaction: it may use the store's read-only
// queries (they see the same snapshot), except status().
using HoldBack = std::function<bool(const QueuedJob&)>;
// Which of the jobs lease_next may take (the queued, not held jobs of the
// oldest sweep that has any, in the index order below) it takes: an index
// into the list. Same rules as HoldBack. Without one, the first.
using QueuePick = std::function<std::size_t(const std::vector<QueuedJob>&)>;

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
  std::string status;  // converged | budget_exhausted | unstable | invalid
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

// ---- the store ---------------------------------------------------------------

class Db;

class Store {
 public:
  // Opens (creating if missing) and migrates to the current schema version.
  // clock: null means SystemClock; the store keeps the pointer, the caller
  // keeps the clock alive.
  explicit Store(const std::string& path, const Clock* clock = nullptr);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  const std::string& path() const { return path_; }
  double now() const;

  // Adds the jobs under `sweep` (created if new). Every spec is validated and
  // canonicalised (job_identity.h) before anything is written; one bad spec
  // throws JobError with its reason and writes nothing. A job already in the
  // store, under any sweep, is not added again: it counts as existing and is
  // linked to this sweep as well. Duplicates within `specs` are one job.
  // warm_start: the sweep's jobs are warm-started (docs/store.md); recorded
  // on the sweep in the same transaction, so no job of it is ever leased
  // without it. A later submit without it does not clear it.
  SubmitCounts submit(const std::string& sweep, const std::vector<nlohmann::json>& specs,
                      bool warm_start = false);

  // Switches warm start on or off for an existing sweep (throws StoreError
  // for an unknown one). Jobs already started keep the start they had.
  void set_warm_start(const std::string& sweep, bool on);

  // Takes the first queued job in queue order (see top) that `hold` does not
  // hold back (none held without `hold`), marks it running for `worker_id`
  // until now + lease_seconds, increments its attempt, and returns it with
  // its latest checkpoint. None when nothing is queued or every queued job is
  // held.
  // `pick`, when given, chooses among the jobs not held back of the oldest
  // sweep that has any (scheduler/lease_order.h: longest predicted first).
  std::optional<Lease> lease_next(const std::string& worker_id, double lease_seconds, const HoldBack& hold = {},
                                  const QueuePick& pick = {});

  // Extends a running lease to now + lease_seconds and records progress.
  Verdict renew(const std::string& job_id, std::int64_t attempt, const JobProgress& progress,
                double lease_seconds);

  // Keeps `blob` as the job's latest checkpoint (replacing the previous one).
  // Refused when stale.
  Verdict store_checkpoint(const std::string& job_id, std::int64_t attempt, double strain,
                           const Blob& blob);

  // Stores the result of a running attempt: it must parse and validate
  // (common/result_json.h) and its job echo must have the job's phi and rate.
  // converged / budget_exhausted -> done, unstable / invalid -> failed with the
  // result's reason. `final_checkpoint`, when given, replaces the checkpoint
  // so that extend() can continue from the final state. Delivering the same
  // attempt's result again is accepted as "duplicate" and changes nothing; a
  // job never completes twice for one attempt.
  // `final_state`, when given (extended XYZ text, docs/protocol.md
  // `result.final_state`), is kept as the job's final state in the same
  // transaction (final_states): what a warm start of its chain hands on.
  Verdict complete(const std::string& job_id, std::int64_t attempt, const std::string& result_json,
                   const Blob* final_checkpoint = nullptr, const std::string* final_state = nullptr);

  // Fixes the start of a running attempt's warm start: `source_id` and a
  // copy of that job's final state, with a "warm-start" event "from
  // SOURCE_ID". Kept for every later lease of the job. Refused when stale,
  // when the source has no final state, or when a start is recorded already.
  Verdict record_warm_start(const std::string& job_id, std::int64_t attempt, const std::string& source_id);

  // A running attempt blew up and is to run again with dt halved: running ->
  // queued keeping the checkpoint, with the attempt and `text` recorded as
  // the job's retry (columns jobs.retry_attempt, retry_text) and an event
  // "retry-halve-dt" in the same transaction. Refused when stale.
  Verdict retry(const std::string& job_id, std::int64_t attempt, const std::string& text);

  // The worker gave up on a running attempt (bad spec, crash it caught):
  // running -> failed with the reason; final.
  Verdict fail(const std::string& job_id, std::int64_t attempt, const std::string& reason);

  // The worker hands a running job back unfinished (it is stopping): running
  // -> queued, keeping the checkpoint.
  Verdict release(const std::string& job_id, std::int64_t attempt, const std::string& reason);

  // Records who holds the running lease (job, attempt): its token, the
  // taker's CURVE key and the spec as sent. Refused when stale.
  Verdict bind_lease(const std::string& job_id, std::int64_t attempt, const LeaseBinding& binding);

  // Drops the job's stored checkpoint (it cannot be restored: `why`), with an
  // event "checkpoint-discarded"; the job then starts from the beginning.
  // False when it had none.
  bool discard_checkpoint(const std::string& job_id, const std::string& why);

  // Every running job whose lease deadline is before now goes back to queued,
  // keeping its checkpoint; its old attempt is stale from then on.
  std::vector<Requeued> expire_leases();

  // Re-queues interrupted jobs of `sweep` (all sweeps if none): cancelled
  // jobs, and running jobs whose lease has expired; with
  // include_live_leases also running jobs whose lease still holds (only
  // safe when no worker holds them, e.g. `rheosweep run` restarting after
  // Ctrl-C). Done and failed jobs are final and stay.
  std::vector<Requeued> resume(const std::optional<std::string>& sweep, bool include_live_leases = false);

  // Queued and running jobs of `sweep` -> cancelled; a running job's later
  // messages are stale. Returns how many were cancelled. Throws StoreError for
  // an unknown sweep.
  std::int64_t cancel(const std::string& sweep, const std::string& reason = "cancelled by user");
  // The same for single jobs: each id (or a unique prefix of 6+ digits) that
  // is queued or running -> cancelled; others stay. Throws StoreError for an
  // unknown or ambiguous id, with nothing changed.
  std::int64_t cancel_jobs(const std::vector<std::string>& ids, const std::string& reason = "cancelled by user");

  // Done jobs of `sweep` (or the listed ids) whose run.rel_error is above
  // `rel_error` -> queued with run.rel_error = rel_error in their spec. The
  // identity stays (docs/store.md): it is the same job, measured longer, and
  // it continues from its last checkpoint. Returns how many were re-queued.
  // Throws StoreError for an unknown sweep or id, JobError for a bad rel_error.
  // strain_max, when given, raises run.strain_max to at least that value (a
  // job that stopped on its strain budget needs more strain to get tighter).
  // An id may be abbreviated to a unique prefix of at least 6 digits.
  std::int64_t extend(const std::optional<std::string>& sweep, const std::vector<std::string>& ids,
                      double rel_error, std::optional<double> strain_max = std::nullopt);

  // ---- queries (read-only, no transaction needed) ----
  std::optional<JobRow> job(const std::string& job_id) const;
  std::optional<std::string> result_json(const std::string& job_id) const;
  // The latest checkpoint: (attempt that wrote it, strain, blob).
  struct Checkpoint {
    std::int64_t attempt = 0;
    double strain = 0.0;
    Blob blob;
  };
  std::optional<Checkpoint> checkpoint(const std::string& job_id) const;
  // The job's final state (extended XYZ text, as its worker sent it); none
  // when its result came without one (or from a binary before schema 6).
  std::optional<std::string> final_state(const std::string& job_id) const;
  bool has_final_state(const std::string& job_id) const;
  // The job's recorded warm start; none for a cold start.
  std::optional<WarmStartRecord> warm_start_of(const std::string& job_id) const;
  // The job's recorded retry; none when it was never retried.
  std::optional<RetryRecord> retry_of(const std::string& job_id) const;
  // The binding of the job's latest lease; none before its first bind_lease.
  std::optional<LeaseBinding> lease_binding(const std::string& job_id) const;
  StatusReport status(const std::optional<std::string>& sweep, std::size_t running_limit = 50,
                      double window_s = 3600.0) const;
  std::vector<ResultRow> results(const ResultFilter& filter) const;
  std::vector<std::string> sweeps() const;  // in creation order
  bool has_sweep(const std::string& name) const;
  // Whether the sweep asked for warm starts (throws StoreError for an unknown one).
  bool warm_start(const std::string& sweep) const;
  // Jobs at exactly this phi with a rate strictly above `rate`, any state, by
  // rate then id (index jobs_by_phi): the candidates of a warm-start chain.
  std::vector<PhiJob> jobs_above(double phi, double rate) const;
  std::vector<Event> events(std::int64_t after_seq = 0, std::size_t limit = 1000) const;
  // One job's events in order, optionally of one kind only (index events_by_job).
  std::vector<Event> job_events(const std::string& job_id, const std::string& kind = {}) const;
  // What the cost model learns from (scheduler/cost_model.h): every result
  // that ended in a steady state with an estimate of sigma, oldest first.
  // Reads a few fields of each result JSON in SQL (scheduler/cost_store.cpp).
  std::vector<cost::Observation> cost_observations() const;
  // The queued and running jobs of `sweep` (all sweeps if none), in queue
  // order (scheduler/cost_store.cpp).
  std::vector<UnfinishedJob> unfinished_jobs(const std::optional<std::string>& sweep) const;
  // Number of queued jobs (the broker polls this to pick up a new submit).
  std::int64_t queued_count() const;

  // Appends to the event log (its own transaction).
  void log_event(const std::string& job_id, const std::string& kind, const std::string& text);

 private:
  std::string path_;
  SystemClock system_clock_;
  const Clock* clock_;
  std::unique_ptr<Db> db_;
};

}  // namespace rheo
