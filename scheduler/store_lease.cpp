// Store::lease_next (scheduler/store.h, docs/store.md "Queue order"): the
// choice is made in a read snapshot, outside the write lock, and the lease is
// a short write that takes the chosen job only if it is still queued at the
// attempt read (a compare-and-set). A connection that loses the race to
// another one reads again; every lost race means another connection leased
// a job (or changed one), so the loop ends.
//
// The read is one query down the queue index (and one up the far end of the
// sweep's queue for a pick) that brings, per row, what the hold-back test and
// the pick need: the job's warm-start flag, whether it has a checkpoint or a
// recorded warm start, and the nearest queued or running job of its
// warm-start chain at a higher rate (a subquery on jobs_by_phi that stops at
// the first match), so the hold-back does not query per row.
#include "scheduler/store.h"

#include <algorithm>
#include <set>

#include "scheduler/sqlite_db.h"
#include "scheduler/store_sql.h"
#include "scheduler/warm_start.h"

namespace rheo {

using nlohmann::json;
using store_sql::add_event;
using store_sql::check_lease_seconds;
using store_sql::num;

namespace {

// At most this many rows from each end of the chosen sweep's queue are
// offered to a pick (the highest rates, where each phi's early point is, and
// the lowest, where the longest jobs are), so a lease costs the same in a
// sweep of 10^5 jobs as of 10^3.
constexpr std::size_t kPickWindow = 256;

// json_extract(ALIAS.spec, '$.n', '$.seed', ...): the chain's fields as one
// JSON array text. Canonical specs write each value one way, so equal texts
// are equal values.
std::string chain_key(const std::string& alias) {
  std::string sql = "json_extract(" + alias + ".spec";
  for (const std::string& f : warm_start::chain_fields()) sql += ", '$." + f + "'";
  return sql + ")";
}

// The columns of read_queued, for queued rows `j`.
std::string queued_select() {
  return "SELECT j.id, j.spec, EXISTS (SELECT 1 FROM sweep_jobs sj JOIN sweeps s ON s.id = sj.sweep_id "
         "WHERE sj.job_id = j.id AND s.warm_start = 1), EXISTS (SELECT 1 FROM checkpoints c WHERE c.job_id = j.id), "
         "j.sweep_id, EXISTS (SELECT 1 FROM warm_starts w WHERE w.job_id = j.id), j.attempt, "
         "COALESCE((SELECT a.id FROM jobs a WHERE a.phi = j.phi AND a.rate > j.rate AND a.state IN ('queued', "
         "'running') AND " + chain_key("a") + " = " + chain_key("j") + " ORDER BY a.rate, a.id LIMIT 1), '') "
         "FROM jobs j WHERE j.state = 'queued'";
}

QueuedJob read_queued(const Statement& q) {
  QueuedJob job;
  job.job_id = q.text(0);
  job.spec = json::parse(q.text(1));
  job.warm_start = q.int64(2) != 0;
  job.has_checkpoint = q.int64(3) != 0;
  job.has_warm_start = q.int64(5) != 0;
  job.attempt = q.int64(6);
  job.unfinished_above = q.text(7);
  return job;
}

}  // namespace

std::optional<QueuedJob> Store::choose_queued(const HoldBack& hold, const QueuePick& pick) const {
  ReadTransaction snapshot(*db_);
  // Walks the index jobs_queue: the queue order of docs/store.md. The cursor
  // stops at the first job not held back, so without holds this is the first
  // row. With a pick it reads on in that job's sweep, at most kPickWindow
  // rows from each end of its queue.
  const std::string select = queued_select();
  auto q = db_->prepare(select + " ORDER BY j.sweep_id, j.rate DESC, j.phi, j.id");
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
    QueuedJob job = read_queued(q);
    seen.insert(job.job_id);
    if (hold && hold(job)) continue;
    sweep_of_first = q.int64(4);
    candidates.push_back(std::move(job));
    if (!pick) break;
  }
  if (pick && window_full) {
    auto low = db_->prepare(select + " AND j.sweep_id = ? ORDER BY j.rate ASC, j.phi DESC, j.id DESC LIMIT ?");
    low.bind(1, *sweep_of_first).bind(2, static_cast<std::int64_t>(kPickWindow));
    while (low.step()) {
      if (seen.count(low.text(0))) break;  // the two ends met
      QueuedJob job = read_queued(low);
      if (hold && hold(job)) continue;
      candidates.push_back(std::move(job));
    }
  }
  std::optional<QueuedJob> chosen;
  if (!candidates.empty()) {
    const std::size_t k = pick ? std::min(pick(candidates), candidates.size() - 1) : 0;
    chosen = std::move(candidates[k]);
  }
  snapshot.commit();
  return chosen;
}

std::optional<Lease> Store::lease_next(const std::string& worker_id, double lease_seconds, const HoldBack& hold,
                                       const QueuePick& pick) {
  if (worker_id.empty()) throw StoreError("worker_id: must not be empty");
  check_lease_seconds(lease_seconds);
  for (;;) {
    const std::optional<QueuedJob> chosen = choose_queued(hold, pick);
    if (!chosen) return std::nullopt;
    const double t = now();
    Transaction tx(*db_);
    Lease lease;
    lease.job_id = chosen->job_id;
    lease.warm_start = chosen->warm_start;
    lease.deadline = t + lease_seconds;
    db_->prepare(
           "UPDATE jobs SET state = 'running', attempt = attempt + 1, worker = ?, lease_deadline = ?, "
           "reason = '', particle_steps_per_s = 0, updated = ? WHERE id = ? AND state = 'queued' AND attempt = ?")
        .bind(1, worker_id)
        .bind(2, lease.deadline)
        .bind(3, t)
        .bind(4, lease.job_id)
        .bind(5, chosen->attempt)
        .run();
    if (db_->changes() == 0) continue;  // taken or changed since the read: roll back, read again
    {
      auto q = db_->prepare("SELECT attempt, spec FROM jobs WHERE id = ?");
      q.bind(1, lease.job_id);
      q.step();
      lease.attempt = q.int64(0);
      lease.spec = json::parse(q.text(1));
    }
    {
      auto q = db_->prepare("SELECT strain, blob FROM checkpoints WHERE job_id = ?");
      q.bind(1, lease.job_id);
      if (q.step()) {
        lease.checkpoint_strain = q.real(0);
        lease.checkpoint = q.blob(1);
      }
    }
    add_event(*db_, t, lease.job_id, "lease",
              "attempt " + std::to_string(lease.attempt) + " to " + worker_id +
                  (lease.checkpoint ? " from checkpoint at strain " + num(lease.checkpoint_strain) : ""));
    tx.commit();
    return lease;
  }
}

}  // namespace rheo
