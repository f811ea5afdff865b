// The store's read model (scheduler/store.h): rows and lists, each one
// statement (or one read snapshot), no writes. `status` is in
// scheduler/store_status.cpp, the cost model's reads in cost_store.cpp.
#include "scheduler/store.h"

#include "scheduler/sqlite_schema.h"
#include "scheduler/store_sql.h"

namespace rheo {

using nlohmann::json;
using store_sql::kJobColumns;
using store_sql::read_job_row;
using store_sql::require_sweep;
using store_sql::sweep_id;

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

}  // namespace rheo
