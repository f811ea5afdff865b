#include "scheduler/plan.h"

#include <algorithm>

#include "common/job_json.h"
#include "scheduler/store.h"

namespace rheo {

Plan make_plan(const cost::Model& model, std::vector<PlanItem> items, int workers, schedule::Order order,
               const std::set<double>& started) {
  Plan plan;
  plan.workers = std::max(workers, 1);
  plan.order = order;
  std::vector<schedule::Task> tasks;
  std::vector<JobSpec> jobs;
  std::vector<bool> warm;
  for (PlanItem& it : items) {
    it.predicted = it.running ? model.predict_running(it.job, it.strain_done, it.rel_error) : model.predict(it.job);
    const double done = static_cast<double>(it.steps_done) * it.job.n;
    it.particle_steps_left = std::max(0.0, it.predicted.particle_steps - done);
    if (it.running && it.particle_steps_left <= 0.0) {
      // Past its prediction and still running: assume it needs as long
      // again as a tenth of what it did (the prediction was short).
      it.particle_steps_left = 0.1 * done;
    }
    it.seconds_left = it.running && it.particle_steps_per_s > 0.0
                          ? it.particle_steps_left / it.particle_steps_per_s  // sampling included: a wall-clock speed
                          : model.run_seconds(it.job, it.particle_steps_left / it.job.n) +
                                (it.running ? 0.0 : model.overhead_s());
    plan.cpu_s += it.seconds_left;
    plan.particle_steps += it.particle_steps_left;
    schedule::Task t;
    t.job_id = it.job_id;
    t.phi = it.job.phi;
    t.rate = it.job.rate;
    t.seconds = it.seconds_left;
    t.running = it.running;
    tasks.push_back(t);
    jobs.push_back(it.job);
    warm.push_back(it.warm_start);
  }
  schedule::link_chains(tasks, jobs, warm);
  plan.queue = schedule::queue_order(tasks, order, started);
  plan.schedule = schedule::list_schedule(tasks, plan.queue, plan.workers);
  plan.items = std::move(items);
  return plan;
}

namespace {

// The speeds the running jobs' workers report (their threads included).
std::vector<double> running_speeds(const std::vector<UnfinishedJob>& left) {
  std::vector<double> v;
  for (const UnfinishedJob& u : left)
    if (u.state == JobState::running && u.progress.particle_steps_per_s > 0.0)
      v.push_back(u.progress.particle_steps_per_s);
  return v;
}

}  // namespace

std::optional<Eta> predict_eta(const Store& store, const std::optional<std::string>& sweep, int workers,
                               schedule::Order order) {
  const std::vector<UnfinishedJob> left = store.unfinished_jobs(sweep);
  std::vector<cost::Observation> obs = store.cost_observations();
  std::set<double> started;
  for (const auto& o : obs) started.insert(o.phi);
  // The speed: learned from finished jobs when any reported one; before
  // that, the median of what the running jobs' workers report; the prior
  // only when neither has.
  const std::vector<double> live = running_speeds(left);
  cost::Model model(obs);
  Eta eta;
  eta.speed_from = SpeedSource::finished_jobs;
  if (model.speed_observations() == 0) {
    eta.speed_from = SpeedSource::prior;
    if (!live.empty()) {
      cost::Prior prior;
      prior.particle_steps_per_s = cost::median(live);
      model = cost::Model(std::move(obs), prior);
      eta.speed_from = SpeedSource::running_jobs;
    }
  }
  eta.observations = model.observations();
  eta.particle_steps_per_s = model.particle_steps_per_s();
  if (left.empty()) return eta;
  std::vector<PlanItem> items;
  int running = 0;
  for (const UnfinishedJob& u : left) {
    PlanItem it;
    it.job_id = u.job_id;
    it.job = job_from_json(u.spec);
    it.warm_start = u.warm_start;
    it.running = u.state == JobState::running;
    it.strain_done = u.progress.strain;
    it.rel_error = u.progress.rel_error;
    it.steps_done = u.progress.steps;
    if (it.running) it.particle_steps_per_s = u.progress.particle_steps_per_s;
    running += it.running ? 1 : 0;
    items.push_back(std::move(it));
  }
  eta.workers = workers > 0 ? workers : running;
  if (eta.workers == 0) return std::nullopt;
  const Plan plan = make_plan(model, std::move(items), eta.workers, order, started);
  eta.seconds = plan.schedule.makespan;
  for (const PlanItem& it : plan.items) eta.own_speed_jobs += it.running && it.particle_steps_per_s > 0.0;
  eta.particle_steps_left = plan.particle_steps;
  return eta;
}

}  // namespace rheo
