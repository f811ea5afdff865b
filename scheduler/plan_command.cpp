#include "scheduler/plan_command.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "common/job_json.h"
#include "scheduler/job_identity.h"
#include "scheduler/plan.h"
#include "scheduler/plan_pooled.h"
#include "scheduler/report.h"
#include "scheduler/report_replicas.h"
#include "scheduler/store.h"

namespace rheo {

namespace {

struct Usage : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

int run_plan(const GridArgs& grid, const PlanOptions& o) {
  if (o.workers < 1 || o.workers > 100000)
    throw Usage("--workers: must be in [1, 100000] (got " + std::to_string(o.workers) + ")");
  if (o.format != "table" && o.format != "json")
    throw Usage("--format: must be table or json (got \"" + o.format + "\")");
  if (o.pooled_error && !o.db)
    throw Usage("--pooled-error: needs --db, the store whose runs at the planned points measure their scatter");
  if (o.pooled_error && !(*o.pooled_error > 0.0 && *o.pooled_error < 1.0))
    throw Usage("--pooled-error: must be in (0, 1), a relative error such as 0.02 (got " + fmt("%g", *o.pooled_error) +
                ")");
  const schedule::Order order = schedule::order_from_string("--order", o.order);
  const SweepRequest req = build_sweep(grid);
  std::vector<PlanItem> items;
  for (const auto& spec : req.specs) {
    PlanItem it;
    it.job = job_from_json(spec);
    it.job_id = job_identity(spec).id;
    it.warm_start = o.warm_start;
    items.push_back(std::move(it));
  }
  std::vector<cost::Observation> obs;
  std::vector<report::Point> pooled;  // the sweep's finished runs, pooled as the report pools them
  std::map<std::string, JobState> state_of;  // the sweep's jobs in the store
  if (o.db) {
    if (!std::filesystem::exists(*o.db)) throw Usage("--db " + *o.db + ": no such database");
    const Store store(*o.db, Store::ReadOnly{});
    obs = store.cost_observations();
    if (store.has_sweep(req.sweep)) {
      pooled = report::pool_replicas(report::load_store(store, req.sweep, "").points);
      ResultFilter filter;
      filter.sweep = req.sweep;
      for (const ResultRow& row : store.results(filter)) state_of[row.job_id] = row.state;
    }
  }
  std::vector<JobSpec> planned;
  std::vector<bool> will_run;
  for (const PlanItem& it : items) {
    planned.push_back(it.job);
    const auto st = state_of.find(it.job_id);
    will_run.push_back(st == state_of.end() || st->second == JobState::queued || st->second == JobState::running);
  }
  const std::vector<PooledForecast> forecasts =
      forecast_pooled(pooled, planned, will_run, o.pooled_error.value_or(0.0));
  const cost::Model model(std::move(obs));
  const Plan plan = make_plan(model, items, o.workers, order);
  const schedule::Order other = order == schedule::Order::lpt ? schedule::Order::rate : schedule::Order::lpt;
  const Plan alt = make_plan(model, items, o.workers, other);
  const double speed = model.particle_steps_per_s();

  if (o.format == "json") {
    nlohmann::json jobs = nlohmann::json::array();
    for (std::size_t k : plan.queue) {
      const PlanItem& it = plan.items[k];
      const cost::Prediction& p = it.predicted;
      jobs.push_back({{"job_id", it.job_id}, {"phi", it.job.phi}, {"rate", it.job.rate}, {"n", it.job.n},
                      {"mu", it.job.model.mu}, {"transient_strain", p.transient_strain}, {"measure_strain", p.measure_strain},
                      {"strain", p.strain}, {"ends_by", p.ends_by}, {"steps", p.steps},
                      {"particle_steps", p.particle_steps}, {"cpu_s", it.seconds_left},
                      {"start_s", plan.schedule.start[k]}, {"worker", plan.schedule.worker[k]}});
    }
    nlohmann::json out = {{"sweep", req.sweep},
                          {"jobs", jobs},
                          {"particle_steps", plan.particle_steps},
                          {"cpu_hours", plan.cpu_s / 3600.0},
                          {"workers", plan.workers},
                          {"warm_start", o.warm_start},
                          {"learned_from", model.observations()},
                          {"particle_steps_per_s", speed},
                          {"makespan_s", {{schedule::to_string(order), plan.schedule.makespan},
                                          {schedule::to_string(other), alt.schedule.makespan}}}};
    nlohmann::json pooled_out = nlohmann::json::array();
    for (const PooledForecast& f : forecasts) {
      const report::Point& p = *f.point;
      nlohmann::json row = {{"phi", p.phi},          {"rate", p.rate},       {"n", p.n},
                            {"mu", p.mu},            {"dt", p.dt},           {"stored_runs", f.stored},
                            {"planned_runs", f.planned}, {"scatter", f.scatter}, {"own_error", f.own},
                            {"pooled_error_now", f.now}, {"pooled_error_planned", f.forecast}};
      if (o.pooled_error) row["runs_for_target"] = f.needed ? nlohmann::json(f.needed) : nlohmann::json(nullptr);
      pooled_out.push_back(row);
    }
    out["pooled"] = pooled_out;
    if (o.pooled_error) out["pooled_error_target"] = *o.pooled_error;
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << "plan of sweep " << req.sweep << ": " << req.shape() << ", "
            << plan.items.size() << " jobs; model "
            << (model.observations() ? "learned from " + std::to_string(model.observations()) + " finished jobs in " + *o.db
                                     : std::string("prior only (no finished jobs") + (o.db ? " in " + *o.db : "") + ")")
            << "\n";
  std::printf("%-8s %-9s %6s %5s %8s %8s %8s  %-14s %10s %10s %9s\n", "phi", "rate", "n", "mu", "transnt", "measure", "strain",
              "ends by", "steps", "CPU s", "start s");
  for (std::size_t k : plan.queue) {
    const PlanItem& it = plan.items[k];
    const cost::Prediction& p = it.predicted;
    std::printf("%-8.4g %-9.3g %6d %5.3g %8.3g %8.3g %8.3g  %-14s %10.3g %10.3g %9.3g\n", it.job.phi, it.job.rate,
                it.job.n, it.job.model.mu, p.transient_strain, p.measure_strain, p.strain, p.ends_by.c_str(), p.steps,
                it.seconds_left, plan.schedule.start[k]);
  }
  std::cout << "total: " << fmt("%.3g", plan.particle_steps) << " particle-steps, " << fmt("%.3g", plan.cpu_s / 3600.0)
            << " CPU-hours (" << fmt("%.0f", plan.cpu_s) << " s) at " << fmt("%.3g", speed)
            << " particle-steps/s per worker ("
            << (model.speed_observations() ? "learned" : "prior") << ")\n";
  std::cout << "makespan on " << plan.workers << " workers: " << fmt("%.0f", plan.schedule.makespan) << " s ("
            << schedule::to_string(order) << " order), " << fmt("%.0f", alt.schedule.makespan) << " s ("
            << schedule::to_string(other) << " order)" << (o.warm_start ? "; warm-start chains respected" : "")
            << "\n";
  if (forecasts.empty()) {
    if (o.pooled_error)
      std::cout << "pooled sigma: no planned point has two or more finished runs with sigma in sweep " << req.sweep
                << " (same N, model and dt) to measure its scatter\n";
    return 0;
  }
  std::cout << "pooled sigma at points where sweep " << req.sweep
            << " has runs (relative errors; the report pools a point's runs, docs/report.md):\n";
  std::printf("%-8s %-9s %6s %5s %8s %7s %8s %7s %7s %8s %8s", "phi", "rate", "n", "mu", "dt", "stored", "scatter",
              "own", "now", "planned", "then");
  if (o.pooled_error) std::printf("  runs for %s", fmt("%g %%", 100.0 * *o.pooled_error).c_str());
  std::printf("\n");
  for (const PooledForecast& f : forecasts) {
    const report::Point& p = *f.point;
    std::printf("%-8.4g %-9.3g %6d %5.3g %8.4g %7d %7.1f%% %6.1f%% %6.1f%% %8d %7.1f%%", p.phi, p.rate, p.n, p.mu, p.dt,
                f.stored, 100.0 * f.scatter, 100.0 * f.own, 100.0 * f.now, f.planned, 100.0 * f.forecast);
    if (o.pooled_error) {
      if (f.needed)
        std::printf("  %d (%d more)", f.needed, std::max(0, f.needed - f.stored - f.planned));
      else
        std::printf("  more than %d", kMaxForecastRuns);
    }
    std::printf("\n");
  }
  return 0;
}

}  // namespace

int plan_command(const GridArgs& grid, const PlanOptions& o) {
  try {
    return run_plan(grid, o);
  } catch (const std::exception& e) {
    // Grid, job, option and store errors are all one line; nothing is written.
    std::cerr << "rheosweep: " << e.what() << '\n';
    return 2;
  }
}

}  // namespace rheo
