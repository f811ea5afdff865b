// Store::lease_next (scheduler/store.h, docs/store.md "Queue order").
#include "scheduler/store.h"

#include <algorithm>
#include <set>

#include "scheduler/sqlite_db.h"
#include "scheduler/store_sql.h"

namespace rheo {

using nlohmann::json;
using store_sql::add_event;
using store_sql::check_lease_seconds;
using store_sql::num;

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

}  // namespace rheo
