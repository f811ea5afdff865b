#pragma once
// A plan: every job's predicted cost (scheduler/cost_model.h) and how the
// jobs fall on K workers in a queue order (scheduler/schedule.h). One
// implementation behind `rheosweep plan` (a grid before it runs), the ETA of
// `rheosweep run` and `status` (what is left of a sweep), and the broker's
// longest-first pick (scheduler/lease_order.h).

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/job_spec.h"
#include "scheduler/cost_model.h"
#include "scheduler/schedule.h"

namespace rheo {

class Store;

struct PlanItem {
  std::string job_id;
  JobSpec job;
  bool warm_start = false;   // chained to the next higher rate of its chain
  bool running = false;      // on a worker now: only what is left of it counts
  double strain_done = 0.0;  // running: progress as last reported
  double rel_error = -1.0;
  std::int64_t steps_done = 0;
  // running: the particle-steps per second its worker reports for it (0:
  // none yet). What is left of it goes at that speed, not the model's.
  double particle_steps_per_s = 0.0;
  // Filled by make_plan:
  cost::Prediction predicted;  // the whole job
  double seconds_left = 0.0;   // on one worker
  double particle_steps_left = 0.0;
};

struct Plan {
  std::vector<PlanItem> items;
  double cpu_s = 0.0;               // sum of seconds_left
  double particle_steps = 0.0;      // sum of particle_steps_left
  int workers = 1;
  schedule::Order order = schedule::Order::lpt;
  std::vector<std::size_t> queue;   // item indices in queue order
  schedule::Schedule schedule;      // schedule.makespan: wall seconds on `workers`
};

// Predicts every item and schedules them. `started`: phi values that already
// have a job running or finished (no early point owed to them).
Plan make_plan(const cost::Model& model, std::vector<PlanItem> items, int workers, schedule::Order order,
               const std::set<double>& started = {});

// Where the ETA's speed comes from.
enum class SpeedSource {
  finished_jobs,  // the cost model's fit to the speeds finished jobs reported
  running_jobs,   // none yet: the median speed the running jobs' workers report
  prior,          // neither: the prior's (cost::Prior::particle_steps_per_s)
};

struct Eta {
  double seconds = 0.0;              // the plan's makespan
  double particle_steps_left = 0.0;
  double particle_steps_per_s = 0.0; // of one worker
  SpeedSource speed_from = SpeedSource::prior;  // of particle_steps_per_s
  int own_speed_jobs = 0;            // running jobs timed at their own reported speed instead
  int workers = 0;
  std::size_t observations = 0;      // finished jobs the model learned from
};
// What is left of `sweep` (all sweeps if none) as the store has it: its
// queued and running jobs, predicted by a model learned from every finished
// job of the store. workers: 0 means as many as jobs are running now.
// None when nothing would move: jobs left but no worker (workers 0 and
// nothing running). Zero seconds when nothing is left.
std::optional<Eta> predict_eta(const Store& store, const std::optional<std::string>& sweep, int workers = 0,
                               schedule::Order order = schedule::Order::lpt);

}  // namespace rheo
