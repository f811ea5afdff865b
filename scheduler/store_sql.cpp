#include "scheduler/store_sql.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace rheo::store_sql {

const char* const kJobColumns =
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

std::optional<Live> live(const Db& db, const std::string& job_id) {
  auto q = db.prepare("SELECT state, attempt FROM jobs WHERE id = ?");
  q.bind(1, job_id);
  if (!q.step()) return std::nullopt;
  return Live{job_state_from_string(q.text(0)), q.int64(1)};
}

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

}  // namespace rheo::store_sql
