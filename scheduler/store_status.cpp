// `status` (scheduler/store.h, docs/store.md "Commands"): counts by state
// from the indexes, the running jobs, and the throughput and ETA arithmetic
// on them, read in one snapshot.
#include "scheduler/store.h"

#include "scheduler/store_sql.h"

namespace rheo {

using store_sql::kJobColumns;
using store_sql::read_job_row;
using store_sql::require_sweep;

namespace {

// (completions - 1) / (last - first) per hour; 0 for fewer than 2
// completions or no time between them (not enough to measure a rate).
double jobs_per_hour(std::int64_t completions, double first, double last) {
  const double span = last - first;
  if (completions < 2 || !(span > 0.0)) return 0.0;
  return 3600.0 * static_cast<double>(completions - 1) / span;
}

// The jobs left at the measured rate: 0 when nothing is left; none without
// a measured rate or with nothing running (no scheduler, no worker: the
// queue does not move, whatever the rate was).
std::optional<double> eta_seconds(std::int64_t remaining, double jobs_per_hour, std::int64_t running) {
  if (remaining == 0) return 0.0;
  if (jobs_per_hour > 0.0 && running > 0) return 3600.0 * static_cast<double>(remaining) / jobs_per_hour;
  return std::nullopt;
}

}  // namespace

StatusReport Store::status(const std::optional<std::string>& sweep, std::size_t running_limit,
                           double window_s) const {
  StatusReport rep;
  rep.now = now();
  rep.window_s = window_s;
  for (JobState s : kAllJobStates) rep.counts[s] = 0;
  std::optional<std::int64_t> sid;
  if (sweep) sid = require_sweep(*db_, *sweep);
  // One read transaction: the counts and the running list agree.
  ReadTransaction snapshot(*db_);
  {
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
      if (rep.completed_in_window > 0) {
        rep.last_completion = q.real(2);
        rep.jobs_per_hour = jobs_per_hour(rep.completed_in_window, q.real(1), q.real(2));
      }
    }
  }
  snapshot.commit();
  rep.eta_s = eta_seconds(rep.counts[JobState::queued] + rep.counts[JobState::running], rep.jobs_per_hour,
                          rep.running_total);
  return rep;
}


}  // namespace rheo
