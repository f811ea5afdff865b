#include "scheduler/plan_command.h"

#include <cstdio>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "common/job_json.h"
#include "scheduler/job_identity.h"
#include "scheduler/plan.h"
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
  if (o.db) {
    if (!std::filesystem::exists(*o.db)) throw Usage("--db " + *o.db + ": no such database");
    obs = Store(*o.db).cost_observations();
  }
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
