#pragma once
// Which job runs when, on K workers, from predicted run times (the cost
// model, scheduler/cost_model.h): the queue orders the broker can follow and
// a list scheduler that plays an order out, for `rheosweep plan`'s makespan
// and the ETA of `run` and `status` (scheduler/cost_eta.h). Pure functions.
//
// Orders (docs/store.md "Queue order"):
//   rate  higher rates first, then lower phi, then job id (the order of the
//         queue index, and the only one before the cost model);
//   lpt   longest predicted first (Graham's LPT rule, within 4/3 of the
//         optimal makespan for independent jobs), after one early point per
//         phi: a phi with nothing started yet first gets its highest-rate
//         job, so every flow curve shows a point early. A job of a
//         warm-start chain counts with the chain below it (its own time plus
//         that of every lower rate of the chain still to run, which can only
//         start after it): the longest chain starts first.
// Chains: a task with `after` starts only when that task has finished.

#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/job_spec.h"

namespace rheo::schedule {

enum class Order { rate, lpt };
const char* to_string(Order o);
// "rate" or "lpt"; throws std::invalid_argument naming `field` and the choices.
Order order_from_string(const std::string& field, const std::string& s);

struct Task {
  std::string job_id;
  double phi = 0.0, rate = 0.0;
  double seconds = 0.0;              // predicted time on one worker (what is left, when running)
  std::optional<std::size_t> after;  // index of the task whose end it waits for
  bool running = false;              // already on a worker: starts at time 0, whatever the order
};

// Sets `after` for each task of a warm-start chain (warm[k], chains by
// warm_start::same_chain): the task of its chain at the nearest higher rate.
void link_chains(std::vector<Task>& tasks, const std::vector<JobSpec>& jobs, const std::vector<bool>& warm);

// The task indices in the order a queue would hand them out. `started`: phi
// values that already have a job running or finished (no early point owed).
std::vector<std::size_t> queue_order(const std::vector<Task>& tasks, Order order,
                                     const std::set<double>& started = {});

// The LPT priority of each task: its seconds plus those of every task that
// waits on it, directly or through the chain.
std::vector<double> chain_priority(const std::vector<Task>& tasks);

struct Schedule {
  double makespan = 0.0;
  std::vector<double> start, finish;  // per task
  std::vector<int> worker;            // per task
};

// Greedy list scheduling: running tasks first (one per worker), then each
// worker that comes free takes the first task in `order` whose chain
// predecessor has finished (waiting for the earliest such finish when none
// is ready). workers >= 1.
Schedule list_schedule(const std::vector<Task>& tasks, const std::vector<std::size_t>& order, int workers);

}  // namespace rheo::schedule
