#pragma once
// `rheosweep plan`: what a grid will cost before it runs (docs/store.md
// "Commands", docs/performance.md "Cost model"): per job the predicted
// strain (transient + measurement), what ends it, steps and CPU seconds;
// the total CPU-hours; the makespan on K workers in the lpt and rate orders
// (scheduler/schedule.h), warm-start chains respected. With --db FILE (an
// existing store) the model learns from that store's finished jobs, and
// where the sweep already has runs at a planned point, the plan forecasts
// that point's pooled sigma error with the planned seeds added, and with
// --pooled-error E how many runs E needs (scheduler/plan_pooled.h); nothing
// is written.

#include <optional>
#include <string>

#include "scheduler/grid.h"

namespace rheo {

struct PlanOptions {
  std::optional<std::string> db;  // learn from this store (must exist)
  int workers = 1;
  bool warm_start = false;
  std::string order = "lpt";
  std::string format = "table";   // table | json
  std::optional<double> pooled_error;  // a target for a point's pooled sigma, relative, in (0, 1)
};

// Exit 0, or 2 with one line on stderr for a bad grid, job or option.
int plan_command(const GridArgs& grid, const PlanOptions& options);

}  // namespace rheo
