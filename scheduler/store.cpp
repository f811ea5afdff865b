#include "scheduler/store.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <sstream>

#include "common/job_json.h"
#include "common/result_json.h"
#include "scheduler/job_identity.h"
#include "scheduler/sqlite_db.h"
#include "scheduler/sqlite_schema.h"

namespace rheo {

using nlohmann::json;

double SystemClock::now() const {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

const char* to_string(JobState s) {
  switch (s) {
    case JobState::queued: return "queued";
    case JobState::running: return "running";
    case JobState::done: return "done";
    case JobState::failed: return "failed";
    case JobState::cancelled: return "cancelled";
  }
  return "?";
}

JobState job_state_from_string(const std::string& s) {
  for (JobState st : {JobState::queued, JobState::running, JobState::done, JobState::failed, JobState::cancelled})
    if (s == to_string(st)) return st;
  throw StoreError("state: must be one of queued, running, done, failed, cancelled (got \"" + s + "\")");
}

namespace {

// Columns of a JobRow, in read_job_row order.
constexpr const char* kJobColumns =
    "j.id, s.name, j.phi, j.rate, j.state, j.attempt, j.worker, j.lease_deadline, j.strain, "
    "j.strain_target, j.phase, j.rel_error, j.steps, j.reason, j.created, j.updated";

JobRow read_job_row(const Statement& q) {
  JobRow r;
  r.id = q.text(0);
  r.sweep = q.text(1);
  r.phi = q.real(2);
  r.rate = q.real(3);
  r.state = job_state_from_string(q.text(4));
  r.attempt = q.int64(5);
  r.worker = q.text(6);
  r.lease_deadline = q.is_null(7) ? 0.0 : q.real(7);
  r.progress.strain = q.real(8);
  r.progress.strain_target = q.real(9);
  r.progress.phase = q.text(10);
  r.progress.rel_error = q.is_null(11) ? -1.0 : q.real(11);
  r.progress.steps = q.int64(12);
  r.reason = q.text(13);
  r.created = q.real(14);
  r.updated = q.real(15);
  return r;
}

void add_event(Db& db, double now, const std::string& job_id, const std::string& kind, const std::string& text) {
  auto q = db.prepare("INSERT INTO events (time, job_id, kind, text) VALUES (?, ?, ?, ?)");
  q.bind(1, now);
  if (job_id.empty())
    q.bind_null(2);
  else
    q.bind(2, job_id);
  q.bind(3, kind).bind(4, text).run();
}

std::string num(double x) {
  std::ostringstream os;
  os.precision(12);
  os << x;
  return os.str();
}

void check_sweep_name(const std::string& name) {
  bool ok = !name.empty() && name.size() <= 200;
  for (unsigned char c : name) ok = ok && c >= 0x20 && c != 0x7f;
  if (!ok) throw StoreError("sweep: must be a name of 1 to 200 printable characters (got \"" + name + "\")");
}

void check_lease_seconds(double s) {
  if (!(std::isfinite(s) && s > 0.0))
    throw StoreError("lease_seconds: must be > 0 (got " + num(s) + ")");
}

std::optional<std::int64_t> sweep_id(const Db& db, const std::string& name) {
  auto q = db.prepare("SELECT id FROM sweeps WHERE name = ?");
  q.bind(1, name);
  if (!q.step()) return std::nullopt;
  return q.int64(0);
}

std::int64_t require_sweep(const Db& db, const std::string& name) {
  auto id = sweep_id(db, name);
  if (!id) throw StoreError("sweep: no sweep named \"" + name + "\" in this database");
  return *id;
}

// A job id, or a unique prefix of at least 6 hex digits, to the full id;
// `what` (the command) starts the message of an unknown or ambiguous one.
std::string resolve_job_id(const Db& db, const std::string& id, const std::string& what) {
  bool hex = id.size() >= 6 && id.size() <= 64;
  for (char c : id) hex = hex && ((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'));
  if (!hex) throw StoreError(what + ": job id must be 6 to 64 lower-case hex digits (got \"" + id + "\")");
  auto q = db.prepare("SELECT id FROM jobs WHERE id >= ? AND id < ? LIMIT 2");
  q.bind(1, id).bind(2, id + "g");  // 'g' sorts after every hex digit: the prefix range
  std::vector<std::string> hits;
  while (q.step()) hits.push_back(q.text(0));
  if (hits.empty()) throw StoreError(what + ": unknown job id " + id);
  if (hits.size() > 1) throw StoreError(what + ": job id prefix " + id + " is ambiguous");
  return hits.front();
}

// The current state and attempt of a job; none if unknown.
struct Live {
  JobState state;
  std::int64_t attempt;
};

std::optional<Live> live(const Db& db, const std::string& job_id) {
  auto q = db.prepare("SELECT state, attempt FROM jobs WHERE id = ?");
  q.bind(1, job_id);
  if (!q.step()) return std::nullopt;
  return Live{job_state_from_string(q.text(0)), q.int64(1)};
}

// Why a message about (job, attempt) for a running lease is stale, or "" if
// it is current.
std::string staleness(const std::optional<Live>& l, const std::string& job_id, std::int64_t attempt) {
  if (!l) return "unknown job " + job_id;
  if (l->attempt != attempt)
    return "stale attempt " + std::to_string(attempt) + " (current " + std::to_string(l->attempt) + ")";
  if (l->state != JobState::running) return std::string("job is ") + to_string(l->state);
  return "";
}

bool finite_all(std::initializer_list<double> xs) {
  for (double x : xs)
    if (!std::isfinite(x)) return false;
  return true;
}

}  // namespace

// ---------------------------------------------------------------------------

Store::Store(const std::string& path, const Clock* clock)
    : path_(path), clock_(clock ? clock : &system_clock_), db_(std::make_unique<Db>(path)) {
  migrate(*db_);
}

Store::~Store() = default;

double Store::now() const { return clock_->now(); }

SubmitCounts Store::submit(const std::string& sweep, const std::vector<json>& specs, bool warm_start) {
  check_sweep_name(sweep);
  // Validate and canonicalise everything before the first write. Only what
  // the rows need is kept: a JSON tree per job would cost ~3 kB each.
  struct NewJob {
    std::string id, spec;
    double phi, rate, strain_max;
  };
  std::vector<NewJob> jobs;
  jobs.reserve(specs.size());
  for (const json& s : specs) {
    const JobIdentity j = job_identity(s);
    jobs.push_back({j.id, j.full.dump(), j.full.at("phi").get<double>(), j.full.at("rate").get<double>(),
                    j.full.at("run").at("strain_max").get<double>()});
  }

  // Inserting in id order walks the id index sequentially instead of at
  // random (3x faster for a 100 000-job grid); row order means nothing.
  std::sort(jobs.begin(), jobs.end(), [](const NewJob& a, const NewJob& b) { return a.id < b.id; });

  const double t = now();
  SubmitCounts counts;
  Transaction tx(*db_);
  db_->prepare("INSERT OR IGNORE INTO sweeps (name, created) VALUES (?, ?)").bind(1, sweep).bind(2, t).run();
  const std::int64_t sid = *sweep_id(*db_, sweep);
  if (warm_start) db_->prepare("UPDATE sweeps SET warm_start = 1 WHERE id = ?").bind(1, sid).run();
  auto insert = db_->prepare(
      "INSERT OR IGNORE INTO jobs (id, sweep_id, phi, rate, spec, state, strain_target, created, updated) "
      "VALUES (?, ?, ?, ?, ?, 'queued', ?, ?, ?)");
  auto link_new = db_->prepare("INSERT INTO sweep_jobs (sweep_id, job_id, linked) VALUES (?, ?, 0)");
  auto link_existing = db_->prepare(
      "INSERT OR IGNORE INTO sweep_jobs (sweep_id, job_id, linked) "
      "SELECT ?1, ?2, sweep_id != ?1 FROM jobs WHERE id = ?2");
  for (const NewJob& j : jobs) {
    insert.reset();
    insert.bind(1, j.id).bind(2, sid).bind(3, j.phi).bind(4, j.rate);
    insert.bind(5, j.spec).bind(6, j.strain_max).bind(7, t).bind(8, t);
    insert.run();
    const bool added = db_->changes() == 1;
    Statement& link = added ? link_new : link_existing;
    ++(added ? counts.added : counts.existing);
    link.reset();
    link.bind(1, sid).bind(2, j.id).run();
  }
  add_event(*db_, t, "", "submit",
            "sweep " + sweep + ": " + std::to_string(counts.added) + " added, " + std::to_string(counts.existing) +
                " existing" + (warm_start ? ", warm start" : ""));
  tx.commit();
  return counts;
}

void Store::set_warm_start(const std::string& sweep, bool on) {
  check_sweep_name(sweep);
  const double t = now();
  Transaction tx(*db_);
  const std::int64_t sid = require_sweep(*db_, sweep);
  db_->prepare("UPDATE sweeps SET warm_start = ? WHERE id = ?").bind(1, on ? 1 : 0).bind(2, sid).run();
  add_event(*db_, t, "", "warm-start", "sweep " + sweep + ": warm start " + (on ? "on" : "off"));
  tx.commit();
}

std::optional<Lease> Store::lease_next(const std::string& worker_id, double lease_seconds, const HoldBack& hold,
                                       const QueuePick& pick) {
  if (worker_id.empty()) throw StoreError("worker_id: must not be empty");
  check_lease_seconds(lease_seconds);
  const double t = now();
  Transaction tx(*db_);
  std::string id;
  bool warm = false;
  {
    // Walks the index jobs_queue: the queue order of docs/store.md. The
    // cursor stops at the first job not held back, so without holds this is
    // the first row, as before. With a pick it reads on in that job's sweep,
    // at most kPickWindow rows from each end of its queue (the highest rates,
    // where each phi's early point is, and the lowest, where the longest jobs
    // are), so a lease costs the same in a sweep of 10^5 jobs as of 10^3.
    constexpr std::size_t kPickWindow = 256;
    const std::string columns =
        "SELECT j.id, j.spec, EXISTS (SELECT 1 FROM sweep_jobs sj JOIN sweeps s ON s.id = sj.sweep_id "
        "WHERE sj.job_id = j.id AND s.warm_start = 1), EXISTS (SELECT 1 FROM checkpoints c WHERE c.job_id = j.id), "
        "j.sweep_id, EXISTS (SELECT 1 FROM warm_starts w WHERE w.job_id = j.id) FROM jobs j WHERE j.state = 'queued'";
    auto q = db_->prepare(columns + " ORDER BY j.sweep_id, j.rate DESC, j.phi, j.id");
    std::vector<QueuedJob> candidates;
    std::set<std::string> seen;
    std::optional<std::int64_t> sweep_of_first;
    std::size_t read_after_first = 0;
    bool window_full = false;
    while (q.step()) {
      if (sweep_of_first && q.int64(4) != *sweep_of_first) break;
      if (sweep_of_first && ++read_after_first >= kPickWindow) {
        window_full = true;
        break;
      }
      QueuedJob job{q.text(0), json::parse(q.text(1)), q.int64(2) != 0, q.int64(3) != 0, q.int64(5) != 0};
      seen.insert(job.job_id);
      if (hold && hold(job)) continue;
      sweep_of_first = q.int64(4);
      candidates.push_back(std::move(job));
      if (!pick) break;
    }
    if (pick && window_full) {
      auto low = db_->prepare(columns + " AND j.sweep_id = ? ORDER BY j.rate ASC, j.phi DESC, j.id DESC LIMIT ?");
      low.bind(1, *sweep_of_first).bind(2, static_cast<std::int64_t>(kPickWindow));
      while (low.step()) {
        if (seen.count(low.text(0))) break;  // the two ends met
        QueuedJob job{low.text(0), json::parse(low.text(1)), low.int64(2) != 0, low.int64(3) != 0, low.int64(5) != 0};
        if (hold && hold(job)) continue;
        candidates.push_back(std::move(job));
      }
    }
    if (!candidates.empty()) {
      const std::size_t k = pick ? std::min(pick(candidates), candidates.size() - 1) : 0;
      id = candidates[k].job_id;
      warm = candidates[k].warm_start;
    }
  }
  if (id.empty()) {
    tx.commit();
    return std::nullopt;
  }
  Lease lease;
  lease.job_id = id;
  lease.warm_start = warm;
  lease.deadline = t + lease_seconds;
  db_->prepare(
         "UPDATE jobs SET state = 'running', attempt = attempt + 1, worker = ?, lease_deadline = ?, "
         "reason = '', updated = ? WHERE id = ?")
      .bind(1, worker_id)
      .bind(2, lease.deadline)
      .bind(3, t)
      .bind(4, id)
      .run();
  {
    auto q = db_->prepare("SELECT attempt, spec FROM jobs WHERE id = ?");
    q.bind(1, id);
    q.step();
    lease.attempt = q.int64(0);
    lease.spec = json::parse(q.text(1));
  }
  {
    auto q = db_->prepare("SELECT strain, blob FROM checkpoints WHERE job_id = ?");
    q.bind(1, id);
    if (q.step()) {
      lease.checkpoint_strain = q.real(0);
      lease.checkpoint = q.blob(1);
    }
  }
  add_event(*db_, t, id, "lease",
            "attempt " + std::to_string(lease.attempt) + " to " + worker_id +
                (lease.checkpoint ? " from checkpoint at strain " + num(lease.checkpoint_strain) : ""));
  tx.commit();
  return lease;
}

Verdict Store::renew(const std::string& job_id, std::int64_t attempt, const JobProgress& p, double lease_seconds) {
  check_lease_seconds(lease_seconds);
  if (!finite_all({p.strain, p.strain_target, p.rel_error}) || p.steps < 0)
    return Verdict::refused("progress: strain, strain_target and rel_error must be finite, steps >= 0");
  const double t = now();
  Transaction tx(*db_);
  if (auto why = staleness(live(*db_, job_id), job_id, attempt); !why.empty()) return Verdict::refused(why);
  auto q = db_->prepare(
      "UPDATE jobs SET lease_deadline = ?, strain = ?, strain_target = ?, phase = ?, rel_error = ?, steps = ?, "
      "updated = ? WHERE id = ?");
  q.bind(1, t + lease_seconds).bind(2, p.strain).bind(3, p.strain_target).bind(4, p.phase.substr(0, 32));
  if (p.rel_error < 0)
    q.bind_null(5);
  else
    q.bind(5, p.rel_error);
  q.bind(6, p.steps).bind(7, t).bind(8, job_id).run();
  tx.commit();
  return Verdict::ok();
}

Verdict Store::bind_lease(const std::string& job_id, std::int64_t attempt, const LeaseBinding& b) {
  Transaction tx(*db_);
  if (auto why = staleness(live(*db_, job_id), job_id, attempt); !why.empty()) return Verdict::refused(why);
  db_->prepare("INSERT OR REPLACE INTO leases (job_id, attempt, token, peer_key, spec) VALUES (?, ?, ?, ?, ?)")
      .bind(1, job_id)
      .bind(2, attempt)
      .bind(3, b.token)
      .bind(4, b.peer_key)
      .bind(5, b.spec)
      .run();
  tx.commit();
  return Verdict::ok();
}

bool Store::discard_checkpoint(const std::string& job_id, const std::string& why) {
  const double t = now();
  Transaction tx(*db_);
  auto q = db_->prepare("DELETE FROM checkpoints WHERE job_id = ?");
  q.bind(1, job_id).run();
  const bool had = db_->changes() > 0;
  if (had) add_event(*db_, t, job_id, "checkpoint-discarded", why);
  tx.commit();
  return had;
}

Verdict Store::store_checkpoint(const std::string& job_id, std::int64_t attempt, double strain, const Blob& blob) {
  if (!(std::isfinite(strain) && strain >= 0.0)) return Verdict::refused("checkpoint.strain: must be >= 0");
  if (blob.empty()) return Verdict::refused("checkpoint: empty blob");
  const double t = now();
  Transaction tx(*db_);
  if (auto why = staleness(live(*db_, job_id), job_id, attempt); !why.empty()) return Verdict::refused(why);
  db_->prepare("INSERT OR REPLACE INTO checkpoints (job_id, attempt, strain, blob, stored) VALUES (?, ?, ?, ?, ?)")
      .bind(1, job_id)
      .bind(2, attempt)
      .bind(3, strain)
      .bind(4, blob)
      .bind(5, t)
      .run();
  add_event(*db_, t, job_id,
            "checkpoint", "attempt " + std::to_string(attempt) + " at strain " + num(strain) + ", " +
                              std::to_string(blob.size()) + " bytes");
  tx.commit();
  return Verdict::ok();
}

Verdict Store::complete(const std::string& job_id, std::int64_t attempt, const std::string& result_text,
                        const Blob* final_checkpoint, const std::string* final_state) {
  // Parse and validate before touching the database.
  const json j = json::parse(result_text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Verdict::refused("result: not valid JSON");
  Result r;
  try {
    r = result_from_json(j);
  } catch (const std::exception& e) {
    return Verdict::refused(e.what());
  }
  if (final_checkpoint && final_checkpoint->empty()) return Verdict::refused("final checkpoint: empty blob");
  if (final_state && final_state->empty()) return Verdict::refused("result.final_state: empty");

  const double t = now();
  Transaction tx(*db_);
  const auto l = live(*db_, job_id);
  if (l && l->attempt == attempt && (l->state == JobState::done || l->state == JobState::failed)) {
    auto q = db_->prepare("SELECT 1 FROM results WHERE job_id = ? AND attempt = ?");
    q.bind(1, job_id).bind(2, attempt);
    if (q.step()) return Verdict::ok("duplicate");  // the same delivery again: already stored
  }
  if (auto why = staleness(l, job_id, attempt); !why.empty()) return Verdict::refused(why);
  {
    auto q = db_->prepare("SELECT phi, rate FROM jobs WHERE id = ?");
    q.bind(1, job_id);
    q.step();
    if (q.real(0) != r.job.phi || q.real(1) != r.job.rate)
      return Verdict::refused("result.job: phi " + num(r.job.phi) + ", rate " + num(r.job.rate) +
                              " do not match the job's phi " + num(q.real(0)) + ", rate " + num(q.real(1)));
  }

  const bool ok = r.status == Status::converged || r.status == Status::budget_exhausted;
  const std::vector<std::string>& names = headline_observables();
  std::string cols, marks;
  for (const auto& n : names) {
    cols += ", " + n + ", " + n + "_err";
    marks += ", ?, ?";
  }
  auto ins = db_->prepare("INSERT OR REPLACE INTO results (job_id, attempt, json, status, strain, steps, wall_s, "
                          "target_met, stored" + cols + ") VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?" + marks + ")");
  ins.bind(1, job_id).bind(2, attempt).bind(3, j.dump()).bind(4, to_string(r.status)).bind(5, r.strain);
  ins.bind(6, r.steps).bind(7, r.wall_s).bind(8, r.target_met ? 1 : 0).bind(9, t);
  int k = 10;
  for (const auto& n : names) {
    auto it = r.observables.find(n);
    if (it == r.observables.end()) {
      ins.bind_null(k++);
      ins.bind_null(k++);
    } else {
      ins.bind(k++, it->second.mean);
      ins.bind(k++, it->second.stderr_);
    }
  }
  ins.run();
  if (final_checkpoint)
    db_->prepare("INSERT OR REPLACE INTO checkpoints (job_id, attempt, strain, blob, stored) VALUES (?, ?, ?, ?, ?)")
        .bind(1, job_id)
        .bind(2, attempt)
        .bind(3, r.strain)
        .bind(4, *final_checkpoint)
        .bind(5, t)
        .run();
  if (final_state)
    db_->prepare("INSERT OR REPLACE INTO final_states (job_id, attempt, xyz, stored) VALUES (?, ?, ?, ?)")
        .bind(1, job_id)
        .bind(2, attempt)
        .bind(3, Blob(final_state->begin(), final_state->end()))
        .bind(4, t)
        .run();
  std::optional<double> rel;
  if (auto s = r.observables.find("sigma"); s != r.observables.end() && s->second.mean != 0.0)
    rel = std::abs(s->second.stderr_ / s->second.mean);
  db_->prepare(
         "UPDATE jobs SET state = ?, worker = NULL, lease_deadline = NULL, reason = ?, strain = ?, steps = ?, "
         "phase = 'done', rel_error = ?, updated = ? WHERE id = ?")
      .bind(1, ok ? "done" : "failed")
      .bind(2, ok ? std::string() : (r.reason.empty() ? std::string(to_string(r.status)) : r.reason))
      .bind(3, r.strain)
      .bind(4, r.steps)
      .bind(5, rel)
      .bind(6, t)
      .bind(7, job_id)
      .run();
  add_event(*db_, t, job_id, "complete",
            "attempt " + std::to_string(attempt) + ": " + to_string(r.status) +
                (r.reason.empty() ? "" : " (" + r.reason + ")"));
  tx.commit();
  return Verdict::ok();
}

Verdict Store::fail(const std::string& job_id, std::int64_t attempt, const std::string& reason) {
  const std::string why_failed = reason.empty() ? "failed" : reason.substr(0, 1000);
  const double t = now();
  Transaction tx(*db_);
  const auto l = live(*db_, job_id);
  if (l && l->attempt == attempt && l->state == JobState::failed) return Verdict::ok("duplicate");
  if (auto why = staleness(l, job_id, attempt); !why.empty()) return Verdict::refused(why);
  db_->prepare("UPDATE jobs SET state = 'failed', worker = NULL, lease_deadline = NULL, reason = ?, updated = ? "
               "WHERE id = ?")
      .bind(1, why_failed)
      .bind(2, t)
      .bind(3, job_id)
      .run();
  add_event(*db_, t, job_id, "fail", "attempt " + std::to_string(attempt) + ": " + why_failed);
  tx.commit();
  return Verdict::ok();
}

Verdict Store::release(const std::string& job_id, std::int64_t attempt, const std::string& reason) {
  const double t = now();
  Transaction tx(*db_);
  if (auto why = staleness(live(*db_, job_id), job_id, attempt); !why.empty()) return Verdict::refused(why);
  db_->prepare("UPDATE jobs SET state = 'queued', worker = NULL, lease_deadline = NULL, updated = ? WHERE id = ?")
      .bind(1, t)
      .bind(2, job_id)
      .run();
  add_event(*db_, t, job_id, "release", "attempt " + std::to_string(attempt) + ": " + reason);
  tx.commit();
  return Verdict::ok();
}

Verdict Store::record_warm_start(const std::string& job_id, std::int64_t attempt, const std::string& source_id) {
  const double t = now();
  Transaction tx(*db_);
  if (auto why = staleness(live(*db_, job_id), job_id, attempt); !why.empty()) return Verdict::refused(why);
  {
    auto q = db_->prepare("SELECT source_id FROM warm_starts WHERE job_id = ?");
    q.bind(1, job_id);
    if (q.step()) return Verdict::refused("warm start already recorded (from " + q.text(0) + ")");
  }
  auto ins = db_->prepare(
      "INSERT INTO warm_starts (job_id, source_id, xyz, chosen) SELECT ?, job_id, xyz, ? FROM final_states "
      "WHERE job_id = ?");
  ins.bind(1, job_id).bind(2, t).bind(3, source_id).run();
  if (db_->changes() == 0) return Verdict::refused("source " + source_id + " has no final state");
  add_event(*db_, t, job_id, "warm-start", "from " + source_id);
  tx.commit();
  return Verdict::ok();
}

Verdict Store::retry(const std::string& job_id, std::int64_t attempt, const std::string& text) {
  const double t = now();
  Transaction tx(*db_);
  if (auto why = staleness(live(*db_, job_id), job_id, attempt); !why.empty()) return Verdict::refused(why);
  db_->prepare(
         "UPDATE jobs SET state = 'queued', worker = NULL, lease_deadline = NULL, retry_attempt = ?, retry_text = ?, "
         "updated = ? WHERE id = ?")
      .bind(1, attempt)
      .bind(2, text)
      .bind(3, t)
      .bind(4, job_id)
      .run();
  add_event(*db_, t, job_id, "retry-halve-dt", text);
  tx.commit();
  return Verdict::ok();
}

std::optional<std::string> Store::final_state(const std::string& job_id) const {
  auto q = db_->prepare("SELECT xyz FROM final_states WHERE job_id = ?");
  q.bind(1, job_id);
  if (!q.step()) return std::nullopt;
  const Blob b = q.blob(0);
  return std::string(b.begin(), b.end());
}

bool Store::has_final_state(const std::string& job_id) const {
  auto q = db_->prepare("SELECT 1 FROM final_states WHERE job_id = ?");
  q.bind(1, job_id);
  return q.step();
}

std::optional<WarmStartRecord> Store::warm_start_of(const std::string& job_id) const {
  auto q = db_->prepare("SELECT source_id, xyz, legacy_path FROM warm_starts WHERE job_id = ?");
  q.bind(1, job_id);
  if (!q.step()) return std::nullopt;
  WarmStartRecord r;
  r.source_id = q.text(0);
  if (!q.is_null(1)) {
    const Blob b = q.blob(1);
    r.xyz = std::string(b.begin(), b.end());
  }
  if (!q.is_null(2)) r.legacy_path = q.text(2);
  return r;
}

std::optional<RetryRecord> Store::retry_of(const std::string& job_id) const {
  auto q = db_->prepare("SELECT retry_attempt, retry_text FROM jobs WHERE id = ? AND retry_text IS NOT NULL");
  q.bind(1, job_id);
  if (!q.step()) return std::nullopt;
  return RetryRecord{q.is_null(0) ? 0 : q.int64(0), q.text(1)};
}

namespace {

// Moves the selected running/cancelled jobs back to queued, keeping their
// checkpoints; `select` returns (id, attempt, worker, has checkpoint).
std::vector<Requeued> requeue(Db& db, double t, Statement& select, const std::string& kind) {
  std::vector<Requeued> out;
  while (select.step())
    out.push_back({select.text(0), select.int64(1), select.text(2), select.int64(3) != 0});
  auto upd = db.prepare(
      "UPDATE jobs SET state = 'queued', worker = NULL, lease_deadline = NULL, reason = '', updated = ? WHERE id = ?");
  for (const Requeued& r : out) {
    upd.reset();
    upd.bind(1, t).bind(2, r.job_id).run();
    add_event(db, t, r.job_id, kind,
              "attempt " + std::to_string(r.attempt) + (r.worker.empty() ? "" : " of " + r.worker) +
                  (r.has_checkpoint ? ", resumes from its checkpoint" : ", no checkpoint"));
  }
  return out;
}

constexpr const char* kRequeueColumns =
    "j.id, j.attempt, COALESCE(j.worker, ''), EXISTS (SELECT 1 FROM checkpoints c WHERE c.job_id = j.id)";

}  // namespace

std::vector<Requeued> Store::expire_leases() {
  const double t = now();
  Transaction tx(*db_);
  auto sel = db_->prepare(std::string("SELECT ") + kRequeueColumns +
                          " FROM jobs j WHERE j.state = 'running' AND j.lease_deadline < ?");
  sel.bind(1, t);
  auto out = requeue(*db_, t, sel, "expire");
  tx.commit();
  return out;
}

std::vector<Requeued> Store::resume(const std::optional<std::string>& sweep, bool include_live_leases) {
  if (sweep) check_sweep_name(*sweep);
  const double t = now();
  Transaction tx(*db_);
  std::string sql = std::string("SELECT ") + kRequeueColumns +
                    " FROM jobs j WHERE (j.state = 'cancelled' OR (j.state = 'running' AND (? OR "
                    "j.lease_deadline < ?)))";
  if (sweep) sql += " AND EXISTS (SELECT 1 FROM sweep_jobs sj WHERE sj.sweep_id = ? AND sj.job_id = j.id)";
  auto sel = db_->prepare(sql);
  sel.bind(1, include_live_leases ? 1 : 0).bind(2, t);
  if (sweep) sel.bind(3, require_sweep(*db_, *sweep));
  auto out = requeue(*db_, t, sel, "resume");
  tx.commit();
  return out;
}

std::int64_t Store::cancel(const std::string& sweep, const std::string& reason) {
  check_sweep_name(sweep);
  const double t = now();
  Transaction tx(*db_);
  const std::int64_t sid = require_sweep(*db_, sweep);
  db_->prepare(
         "UPDATE jobs SET state = 'cancelled', worker = NULL, lease_deadline = NULL, reason = ?, updated = ? "
         "WHERE state IN ('queued', 'running') AND id IN (SELECT job_id FROM sweep_jobs WHERE sweep_id = ?)")
      .bind(1, reason)
      .bind(2, t)
      .bind(3, sid)
      .run();
  const std::int64_t n = db_->changes();
  add_event(*db_, t, "", "cancel", "sweep " + sweep + ": " + std::to_string(n) + " jobs cancelled (" + reason + ")");
  tx.commit();
  return n;
}

std::int64_t Store::cancel_jobs(const std::vector<std::string>& ids, const std::string& reason) {
  const double t = now();
  Transaction tx(*db_);
  std::set<std::string> targets;
  for (const std::string& id : ids) targets.insert(resolve_job_id(*db_, id, "cancel"));
  auto upd = db_->prepare(
      "UPDATE jobs SET state = 'cancelled', worker = NULL, lease_deadline = NULL, reason = ?, updated = ? "
      "WHERE id = ? AND state IN ('queued', 'running')");
  std::int64_t n = 0;
  for (const std::string& id : targets) {
    upd.reset();
    upd.bind(1, reason).bind(2, t).bind(3, id).run();
    if (db_->changes() == 0) continue;
    ++n;
    add_event(*db_, t, id, "cancel", "job cancelled (" + reason + ")");
  }
  tx.commit();
  return n;
}

std::int64_t Store::extend(const std::optional<std::string>& sweep, const std::vector<std::string>& ids,
                           double rel_error, std::optional<double> strain_max) {
  if (!(std::isfinite(rel_error) && rel_error > 0.0 && rel_error <= 1.0))
    throw JobError("extend.rel_error: must be in (0, 1] (got " + num(rel_error) + ")");
  if (strain_max && !(std::isfinite(*strain_max) && *strain_max > 0.0))
    throw JobError("extend.strain_max: must be > 0 (got " + num(*strain_max) + ")");
  if (!sweep && ids.empty()) throw StoreError("extend: name a sweep or at least one job id");
  if (sweep) check_sweep_name(*sweep);
  const double t = now();
  Transaction tx(*db_);
  std::set<std::string> targets;
  if (sweep) {
    auto q = db_->prepare("SELECT job_id FROM sweep_jobs WHERE sweep_id = ?");
    q.bind(1, require_sweep(*db_, *sweep));
    while (q.step()) targets.insert(q.text(0));
  }
  for (const std::string& id : ids) targets.insert(resolve_job_id(*db_, id, "extend"));
  auto sel = db_->prepare("SELECT state, spec FROM jobs WHERE id = ?");
  auto upd = db_->prepare("UPDATE jobs SET spec = ?, strain_target = ?, state = 'queued', reason = '', updated = ? "
                          "WHERE id = ?");
  std::int64_t n = 0;
  for (const std::string& id : targets) {
    sel.reset();
    sel.bind(1, id);
    sel.step();
    if (sel.text(0) != "done") continue;
    json spec = json::parse(sel.text(1));
    json& run = spec["run"];
    const double old = run.at("rel_error").get<double>();
    const bool tighter = rel_error < old;
    const bool longer = strain_max && *strain_max > run.at("strain_max").get<double>();
    if (!tighter && !longer) continue;
    if (tighter) run["rel_error"] = rel_error;
    if (longer) run["strain_max"] = *strain_max;
    spec = job_to_json(job_from_json(spec));  // still a valid job, canonical
    upd.reset();
    upd.bind(1, spec.dump()).bind(2, spec["run"]["strain_max"].get<double>()).bind(3, t).bind(4, id).run();
    add_event(*db_, t, id, "extend",
              "rel_error " + num(old) + " -> " + num(spec["run"]["rel_error"].get<double>()) + ", strain_max " +
                  num(spec["run"]["strain_max"].get<double>()));
    ++n;
  }
  tx.commit();
  return n;
}

// ---- queries ---------------------------------------------------------------

std::optional<JobRow> Store::job(const std::string& job_id) const {
  auto q = db_->prepare(std::string("SELECT ") + kJobColumns +
                        " FROM jobs j JOIN sweeps s ON s.id = j.sweep_id WHERE j.id = ?");
  q.bind(1, job_id);
  if (!q.step()) return std::nullopt;
  return read_job_row(q);
}

std::optional<std::string> Store::result_json(const std::string& job_id) const {
  auto q = db_->prepare("SELECT json FROM results WHERE job_id = ?");
  q.bind(1, job_id);
  if (!q.step()) return std::nullopt;
  return q.text(0);
}

std::optional<Store::Checkpoint> Store::checkpoint(const std::string& job_id) const {
  auto q = db_->prepare("SELECT attempt, strain, blob FROM checkpoints WHERE job_id = ?");
  q.bind(1, job_id);
  if (!q.step()) return std::nullopt;
  return Checkpoint{q.int64(0), q.real(1), q.blob(2)};
}

std::optional<LeaseBinding> Store::lease_binding(const std::string& job_id) const {
  auto q = db_->prepare("SELECT attempt, token, peer_key, spec FROM leases WHERE job_id = ?");
  q.bind(1, job_id);
  if (!q.step()) return std::nullopt;
  return LeaseBinding{q.int64(0), q.text(1), q.text(2), q.text(3)};
}

StatusReport Store::status(const std::optional<std::string>& sweep, std::size_t running_limit,
                           double window_s) const {
  StatusReport rep;
  rep.now = now();
  rep.window_s = window_s;
  for (JobState s : {JobState::queued, JobState::running, JobState::done, JobState::failed, JobState::cancelled})
    rep.counts[s] = 0;
  std::optional<std::int64_t> sid;
  if (sweep) sid = require_sweep(*db_, *sweep);
  // One read transaction: the counts and the running list agree.
  db_->exec("BEGIN");
  try {
    {
      // A sweep's own jobs from the index jobs_by_sweep, plus the few it
      // shares with an older sweep (sweep_jobs.linked) by a join.
      auto q = sid ? db_->prepare("SELECT state, count(*) FROM jobs WHERE sweep_id = ?1 GROUP BY state "
                                  "UNION ALL SELECT j.state, count(*) FROM sweep_jobs sj JOIN jobs j "
                                  "ON j.id = sj.job_id WHERE sj.sweep_id = ?1 AND sj.linked = 1 GROUP BY j.state")
                   : db_->prepare("SELECT state, count(*) FROM jobs GROUP BY state");
      if (sid) q.bind(1, *sid);
      while (q.step()) rep.counts[job_state_from_string(q.text(0))] += q.int64(1);
    }
    rep.running_total = rep.counts[JobState::running];
    {
      std::string sql = std::string("SELECT ") + kJobColumns +
                        " FROM jobs j JOIN sweeps s ON s.id = j.sweep_id WHERE j.state = 'running'";
      if (sid) sql += " AND EXISTS (SELECT 1 FROM sweep_jobs sj WHERE sj.sweep_id = ? AND sj.job_id = j.id)";
      sql += " ORDER BY j.lease_deadline LIMIT ?";
      auto q = db_->prepare(sql);
      int k = 1;
      if (sid) q.bind(k++, *sid);
      q.bind(k, static_cast<std::int64_t>(running_limit));
      while (q.step()) rep.running.push_back(read_job_row(q));
    }
    {
      std::string sql = "SELECT count(*), min(r.stored), max(r.stored) FROM results r";
      if (sid) sql += " JOIN sweep_jobs sj ON sj.job_id = r.job_id AND sj.sweep_id = ?";
      sql += " WHERE r.stored >= ?";
      auto q = db_->prepare(sql);
      int k = 1;
      if (sid) q.bind(k++, *sid);
      q.bind(k, rep.now - window_s);
      q.step();
      rep.completed_in_window = q.int64(0);
      if (rep.completed_in_window > 0) rep.last_completion = q.real(2);
      const double span = rep.completed_in_window > 0 ? q.real(2) - q.real(1) : 0.0;
      if (rep.completed_in_window >= 2 && span > 0.0)
        rep.jobs_per_hour = 3600.0 * static_cast<double>(rep.completed_in_window - 1) / span;
    }
    db_->exec("COMMIT");
  } catch (...) {
    db_->exec("ROLLBACK");
    throw;
  }
  const double remaining =
      static_cast<double>(rep.counts[JobState::queued] + rep.counts[JobState::running]);
  // An ETA needs a measured rate and someone working: with nothing running
  // (no scheduler, no worker) the queue does not move, whatever the rate was.
  if (remaining == 0.0)
    rep.eta_s = 0.0;
  else if (rep.jobs_per_hour > 0.0 && rep.running_total > 0)
    rep.eta_s = 3600.0 * remaining / rep.jobs_per_hour;
  return rep;
}

std::vector<ResultRow> Store::results(const ResultFilter& f) const {
  const std::vector<std::string>& names = headline_observables();
  std::string sql =
      "SELECT j.id, s.name, j.phi, j.rate, j.state, j.attempt, j.reason, r.status, r.strain, r.wall_s, r.steps, "
      "r.target_met, j.spec, r.json";
  for (const auto& n : names) sql += ", r." + n + ", r." + n + "_err";
  if (f.sweep)
    sql += " FROM sweeps s JOIN sweep_jobs sj ON sj.sweep_id = s.id JOIN jobs j ON j.id = sj.job_id";
  else
    sql += " FROM jobs j JOIN sweeps s ON s.id = j.sweep_id";
  sql += " LEFT JOIN results r ON r.job_id = j.id WHERE 1";
  if (f.sweep) sql += " AND s.name = :sweep";
  if (f.phi) sql += " AND abs(j.phi - :phi) <= 1e-9 * abs(:phi)";
  if (f.rate) sql += " AND abs(j.rate - :rate) <= 1e-9 * abs(:rate)";
  if (f.state) sql += " AND j.state = :state";
  sql += " ORDER BY s.id, j.phi, j.rate, j.id";
  auto q = db_->prepare(sql);
  // Each distinct :name is one parameter, numbered in order of appearance.
  int k = 1;
  if (f.sweep) q.bind(k++, *f.sweep);
  if (f.phi) q.bind(k++, *f.phi);
  if (f.rate) q.bind(k++, *f.rate);
  if (f.state) q.bind(k++, std::string(to_string(*f.state)));
  std::vector<ResultRow> out;
  while (q.step()) {
    ResultRow r;
    r.job_id = q.text(0);
    r.sweep = q.text(1);
    r.phi = q.real(2);
    r.rate = q.real(3);
    r.state = job_state_from_string(q.text(4));
    r.attempt = q.int64(5);
    r.reason = q.text(6);
    r.has_result = !q.is_null(7);
    r.spec_json = q.text(12);
    if (r.has_result) {
      r.result_json = q.text(13);
      r.status = q.text(7);
      r.strain = q.real(8);
      r.wall_s = q.real(9);
      r.steps = q.int64(10);
      r.target_met = q.int64(11) != 0;
      int c = 14;
      for (const auto& n : names) {
        if (!q.is_null(c)) r.observables[n] = {q.real(c), q.is_null(c + 1) ? 0.0 : q.real(c + 1)};
        c += 2;
      }
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<std::string> Store::sweeps() const {
  auto q = db_->prepare("SELECT name FROM sweeps ORDER BY id");
  std::vector<std::string> out;
  while (q.step()) out.push_back(q.text(0));
  return out;
}

bool Store::has_sweep(const std::string& name) const { return sweep_id(*db_, name).has_value(); }

bool Store::warm_start(const std::string& sweep) const {
  auto q = db_->prepare("SELECT warm_start FROM sweeps WHERE id = ?");
  q.bind(1, require_sweep(*db_, sweep));
  q.step();
  return q.int64(0) != 0;
}

std::vector<PhiJob> Store::jobs_above(double phi, double rate) const {
  auto q = db_->prepare("SELECT id, rate, state, spec FROM jobs WHERE phi = ? AND rate > ? ORDER BY rate, id");
  q.bind(1, phi).bind(2, rate);
  std::vector<PhiJob> out;
  while (q.step()) out.push_back({q.text(0), q.real(1), job_state_from_string(q.text(2)), json::parse(q.text(3))});
  return out;
}

std::vector<Event> Store::events(std::int64_t after_seq, std::size_t limit) const {
  auto q = db_->prepare(
      "SELECT seq, time, COALESCE(job_id, ''), kind, text FROM events WHERE seq > ? ORDER BY seq LIMIT ?");
  q.bind(1, after_seq).bind(2, static_cast<std::int64_t>(limit));
  std::vector<Event> out;
  while (q.step()) out.push_back({q.int64(0), q.real(1), q.text(2), q.text(3), q.text(4)});
  return out;
}

std::vector<Event> Store::job_events(const std::string& job_id, const std::string& kind) const {
  auto q = db_->prepare(
      "SELECT seq, time, job_id, kind, text FROM events WHERE job_id = ?1 AND (?2 = '' OR kind = ?2) ORDER BY seq");
  q.bind(1, job_id).bind(2, kind);
  std::vector<Event> out;
  while (q.step()) out.push_back({q.int64(0), q.real(1), q.text(2), q.text(3), q.text(4)});
  return out;
}

std::int64_t Store::queued_count() const {
  auto q = db_->prepare("SELECT count(*) FROM jobs WHERE state = 'queued'");
  q.step();
  return q.int64(0);
}

void Store::log_event(const std::string& job_id, const std::string& kind, const std::string& text) {
  const double t = now();
  Transaction tx(*db_);
  add_event(*db_, t, job_id, kind, text);
  tx.commit();
}

}  // namespace rheo
