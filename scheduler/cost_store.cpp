// The store queries that feed the cost model (scheduler/cost_model.h): what
// finished jobs measured, and what is left to run.
#include <cmath>

#include <nlohmann/json.hpp>

#include "scheduler/cost_model.h"
#include "scheduler/sqlite_db.h"
#include "scheduler/store.h"

namespace rheo {

std::vector<cost::Observation> Store::cost_observations() const {
  // json_extract reads the few fields needed without parsing the whole
  // result (functions and notes can be large).
  auto q = db_->prepare(
      "SELECT j.phi, j.rate, json_extract(r.json, '$.job.n'), json_extract(r.json, '$.job.numerics.dt'), "
      "r.strain, json_extract(r.json, '$.steady_state_strain'), "
      "json_extract(r.json, '$.job.run.strain_transient_min'), json_extract(r.json, '$.observables.sigma.mean'), "
      "json_extract(r.json, '$.observables.sigma.stderr'), json_extract(r.json, '$.observables.sigma.n_eff'), "
      "json_extract(r.json, '$.particle_steps_per_s'), r.wall_s, r.steps, "
      "COALESCE(json_extract(r.json, '$.provenance.host'), ''), json_extract(r.json, '$.job.run.sample_strain'), "
      "json_extract(r.json, '$.job.model.mu') "
      "FROM results r JOIN jobs j ON j.id = r.job_id "
      "WHERE r.status IN ('converged', 'planned_length', 'budget_exhausted') AND json_extract(r.json, '$.observables.sigma.n_eff') "
      "IS NOT NULL ORDER BY r.stored");
  std::vector<cost::Observation> out;
  while (q.step()) {
    cost::Observation o;
    o.phi = q.real(0);
    o.rate = q.real(1);
    o.n = static_cast<int>(q.int64(2));
    o.dt = q.real(3);
    o.strain = q.real(4);
    o.steady_strain = q.is_null(5) ? 0.0 : q.real(5);
    o.transient_min = q.is_null(6) ? 0.0 : q.real(6);
    const double mean = q.real(7), stderr_ = q.real(8);
    o.rel_error = mean != 0.0 ? stderr_ / std::abs(mean) : 0.0;
    o.n_eff = q.real(9);
    o.particle_steps_per_s = q.is_null(10) ? 0.0 : q.real(10);
    o.wall_s = q.real(11);
    o.steps = static_cast<double>(q.int64(12));
    o.host = q.text(13);
    o.sample_strain = q.is_null(14) ? 0.01 : q.real(14);
    if (!q.is_null(15)) o.mu = q.real(15);
    out.push_back(std::move(o));
  }
  return out;
}

std::vector<UnfinishedJob> Store::unfinished_jobs(const std::optional<std::string>& sweep) const {
  std::string sql =
      "SELECT j.id, j.state, j.spec, EXISTS (SELECT 1 FROM sweep_jobs sj JOIN sweeps s ON s.id = sj.sweep_id "
      "WHERE sj.job_id = j.id AND s.warm_start = 1), j.phase, j.strain, j.strain_target, j.rel_error, j.steps, "
      "j.particle_steps_per_s "
      "FROM jobs j WHERE j.state IN ('queued', 'running')";
  if (sweep)
    sql += " AND EXISTS (SELECT 1 FROM sweep_jobs sj JOIN sweeps s ON s.id = sj.sweep_id "
           "WHERE sj.job_id = j.id AND s.name = ?)";
  sql += " ORDER BY j.sweep_id, j.rate DESC, j.phi, j.id";
  auto q = db_->prepare(sql);
  if (sweep) q.bind(1, *sweep);
  std::vector<UnfinishedJob> out;
  while (q.step()) {
    UnfinishedJob u;
    u.job_id = q.text(0);
    u.state = job_state_from_string(q.text(1));
    u.spec = nlohmann::json::parse(q.text(2));
    u.warm_start = q.int64(3) != 0;
    u.progress.phase = q.is_null(4) ? "" : q.text(4);
    u.progress.strain = q.is_null(5) ? 0.0 : q.real(5);
    u.progress.strain_target = q.is_null(6) ? 0.0 : q.real(6);
    u.progress.rel_error = q.is_null(7) ? -1.0 : q.real(7);
    u.progress.steps = q.is_null(8) ? 0 : q.int64(8);
    u.progress.particle_steps_per_s = q.is_null(9) ? 0.0 : q.real(9);
    out.push_back(std::move(u));
  }
  return out;
}

}  // namespace rheo
