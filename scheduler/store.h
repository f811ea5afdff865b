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
//
// The class is one API; its parts live in files by role:
//   scheduler/store_types.h        the plain data (states, verdicts, rows)
//   scheduler/store_clock.h        the time seam (SystemClock, ManualClock)
//   scheduler/store_transitions.cpp state changes (submit, ack, complete, fail, requeue, cancel, extend)
//   scheduler/store_lease.cpp      lease_next: the hold-back decision in a read, the lease a short write
//   scheduler/extend_spec.h        the spec editing of extend
//   scheduler/store_queries.cpp    the read model's row reads
//   scheduler/store_status.cpp     `status`: counts, throughput and the ETA arithmetic
//   scheduler/cost_store.cpp       the reads that feed the cost model
//   scheduler/store_sql.h          the SQL helpers these files share (not for callers)

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/blob.h"
#include "common/job_spec.h"
#include "scheduler/store_clock.h"
#include "scheduler/store_error.h"
#include "scheduler/store_types.h"

namespace rheo {

namespace cost {
struct Observation;  // scheduler/cost_model.h
}

// ---- the store ---------------------------------------------------------------

class Db;

class Store {
 public:
  // Opens (creating if missing) and migrates to the current schema version.
  // clock: null means SystemClock; the store keeps the pointer, the caller
  // keeps the clock alive.
  explicit Store(const std::string& path, const Clock* clock = nullptr);
  // Opens an existing store for reading only: nothing is created, migrated
  // or written (`plan --db`). Throws StoreError for a missing file, a file
  // that is not a store, or a schema other than this binary's (a writing
  // command upgrades an older one).
  struct ReadOnly {};
  Store(const std::string& path, ReadOnly);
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
  // Both run in a read snapshot, outside the write lock; the lease itself is
  // a short write that takes the chosen job only if it is still queued at
  // the attempt read, and reads again when another connection took it first
  // (scheduler/store_lease.cpp), so no job is leased twice.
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
  // converged / planned_length / budget_exhausted -> done, unstable / invalid -> failed with the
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

  // ---- queries (read-only, no transaction needed; store_queries.cpp, store_status.cpp) ----
  std::optional<JobRow> job(const std::string& job_id) const;
  std::optional<std::string> result_json(const std::string& job_id) const;
  // The latest checkpoint: (attempt that wrote it, strain, blob).
  using Checkpoint = StoredCheckpoint;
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
  // One pass of lease_next: the job chosen in a read snapshot, or none.
  std::optional<QueuedJob> choose_queued(const HoldBack& hold, const QueuePick& pick) const;

  std::string path_;
  SystemClock system_clock_;
  const Clock* clock_;
  std::unique_ptr<Db> db_;
};

}  // namespace rheo
