// The store's state changes (scheduler/store.h): each one short BEGIN
// IMMEDIATE transaction that checks before it writes (docs/store.md,
// "States and attempts"). lease_next is in scheduler/store_lease.cpp.
#include "scheduler/store.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "common/job_json.h"
#include "common/result_json.h"
#include "scheduler/extend_spec.h"
#include "scheduler/job_identity.h"
#include "scheduler/sqlite_schema.h"
#include "scheduler/store_sql.h"

namespace rheo {

using nlohmann::json;
using store_sql::add_event;
using store_sql::check_lease_seconds;
using store_sql::check_sweep_name;
using store_sql::finite_all;
using store_sql::live;
using store_sql::num;
using store_sql::require_sweep;
using store_sql::resolve_job_id;
using store_sql::staleness;
using store_sql::sweep_id;

Store::Store(const std::string& path, const Clock* clock)
    : path_(path), clock_(clock ? clock : &system_clock_), db_(std::make_unique<Db>(path)) {
  migrate(*db_);
}

Store::Store(const std::string& path, ReadOnly)
    : path_(path), clock_(&system_clock_), db_(std::make_unique<Db>(path, 5000, /*read_only=*/true)) {
  const int have = db_->user_version();
  if (have == 0) throw StoreError(path + ": not a rheosweep store (no schema)");
  if (have != kSchemaVersion)
    throw StoreError(path + ": store schema version " + std::to_string(have) + ", this rheosweep reads " +
                     std::to_string(kSchemaVersion) +
                     (have < kSchemaVersion ? ": any writing command (submit, resume, run) upgrades it"
                                            : ": use a newer binary"));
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

Verdict Store::renew(const std::string& job_id, std::int64_t attempt, const JobProgress& p, double lease_seconds) {
  check_lease_seconds(lease_seconds);
  if (!finite_all({p.strain, p.strain_target, p.rel_error, p.particle_steps_per_s}) || p.steps < 0 ||
      p.particle_steps_per_s < 0)
    return Verdict::refused(
        "progress: strain, strain_target, rel_error and particle_steps_per_s must be finite, steps and "
        "particle_steps_per_s >= 0");
  const double t = now();
  Transaction tx(*db_);
  if (auto why = staleness(live(*db_, job_id), job_id, attempt); !why.empty()) return Verdict::refused(why);
  auto q = db_->prepare(
      "UPDATE jobs SET lease_deadline = ?, strain = ?, strain_target = ?, phase = ?, rel_error = ?, steps = ?, "
      "particle_steps_per_s = ?, updated = ? WHERE id = ?");
  q.bind(1, t + lease_seconds).bind(2, p.strain).bind(3, p.strain_target).bind(4, p.phase.substr(0, 32));
  if (p.rel_error < 0)
    q.bind_null(5);
  else
    q.bind(5, p.rel_error);
  q.bind(6, p.steps).bind(7, p.particle_steps_per_s).bind(8, t).bind(9, job_id).run();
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

  const bool ok = finished_run(r.status);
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
  check_extend_target(rel_error, strain_max);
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
    const json old = json::parse(sel.text(1));
    const std::optional<json> spec = extended_spec(old, rel_error, strain_max);
    if (!spec) continue;
    upd.reset();
    upd.bind(1, spec->dump()).bind(2, (*spec)["run"]["strain_max"].get<double>()).bind(3, t).bind(4, id).run();
    add_event(*db_, t, id, "extend",
              "rel_error " + num(old["run"]["rel_error"].get<double>()) + " -> " +
                  num((*spec)["run"]["rel_error"].get<double>()) + ", strain_max " +
                  num((*spec)["run"]["strain_max"].get<double>()));
    ++n;
  }
  tx.commit();
  return n;
}

void Store::log_event(const std::string& job_id, const std::string& kind, const std::string& text) {
  const double t = now();
  Transaction tx(*db_);
  add_event(*db_, t, job_id, kind, text);
  tx.commit();
}

}  // namespace rheo
