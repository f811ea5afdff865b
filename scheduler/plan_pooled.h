#pragma once
// What a point's pooled sigma will be when the seeds a plan adds have run
// (`rheosweep plan --db`, docs/store.md "Commands"). Where runs hold a level
// for longer than they last, one run's error is not the point's, and the
// report pools a point's runs with the larger of their own error and their
// scatter (scheduler/report_replicas.h). The store's runs at a point measure
// both; this forecasts the pooled error at more runs, and how many runs a
// target needs. No I/O.
//
// From k0 stored runs with levels x_i, mean m and errors e_i: the scatter
// s = sd(x) / m and the runs' own error e = sqrt(mean(e_i^2)) / m. At k
// runs, each like those, the report's pooled relative error is expected at
//   max(e / sqrt(k), t_{k-1}(0.8413) s / sqrt(k)),
// its internal error (sqrt(sum e_i^2) / k) and its external one with the
// sample scatter taken as the truth; at k = k0 this is the report's pooled
// error of the stored runs. A forecast from few stored runs is as uncertain
// as their scatter, about 1 / sqrt(2 (k0 - 1)) relative, and the runs a
// target needs, which go as s^2, twice that.

#include <cstdint>
#include <vector>

#include "common/job_spec.h"
#include "scheduler/report_figure.h"

namespace rheo {

// The pooled relative error expected at k >= 1 runs (above; k = 1: e).
double pooled_error_at(double scatter, double own, int k);

// The fewest runs (>= 2) whose expected pooled error is at most `target`,
// or 0 when more than kMaxForecastRuns would be needed.
inline constexpr int kMaxForecastRuns = 100000;
int runs_for(double scatter, double own, double target);

struct PooledForecast {
  const report::Point* point = nullptr;  // the pooled point of the stored runs (its runs: one per seed)
  int stored = 0;                        // runs of it with sigma
  int planned = 0;                       // planned jobs in its group, at seeds it has not run, that will run
  double scatter = 0.0;                  // sd of the runs' sigma over their mean
  double own = 0.0;                      // the runs' rms error of sigma over their mean
  double now = 0.0;                      // the pooled relative error of the stored runs
  double forecast = 0.0;                 // expected at stored + planned runs
  int needed = 0;                        // runs_for(target), when a target is given (else 0)
};

// For every pooled point of `pooled` (report::pool_replicas of a store's
// results) in the same group (report::pools_with) as some planned job, with
// at least two stored runs with sigma and a positive pooled sigma.
// will_run[i]: planned[i] is a job the store does not have, or has queued or
// running (one it has done, failed or cancelled does not run again when
// submitted). target <= 0: no `needed`. The result points into `pooled`,
// which must outlive it.
std::vector<PooledForecast> forecast_pooled(const std::vector<report::Point>& pooled,
                                            const std::vector<JobSpec>& planned, const std::vector<bool>& will_run,
                                            double target);
std::vector<PooledForecast> forecast_pooled(std::vector<report::Point>&&, const std::vector<JobSpec>&,
                                            const std::vector<bool>&, double) = delete;  // would dangle

}  // namespace rheo
