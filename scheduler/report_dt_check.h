#pragma once
// A point run at two timesteps, compared: the dt bias measured rather than
// bounded. The dt rule (common/dt_rule.h) bounds the bias of sigma from a
// law fitted at phi 0.80 and N 256; where a sweep holds the same point at
// a smaller dt too, the report sets the measured difference beside that
// bound (docs/report.md, "dt checked against a smaller dt"). No I/O.
//
// For pooled points (scheduler/report_replicas.h) that differ only in dt,
// each dt is compared with the smallest, observable by observable:
//   difference  (m - m_ref) / m_ref from the two pooled means, its error
//               from the two pooled errors as independent
//   paired      where the same seeds ran at both dt (the same preparation,
//               scheduler/grid.h), the mean over those seeds of
//               (x_i - x_ref,i) / m_ref, pooled as runs are (pool_runs: the
//               larger of the pairs' own errors and their scatter). When a
//               seed sets a run's level, the pairs cancel it and resolve a
//               bias that the unpaired difference cannot.
//   correlation Pearson r of the shared seeds' levels at the two dt (three
//               seeds or more): near 1, the preparation sets the level; near
//               0, each run's level is its own.

#include <string>
#include <vector>

#include "scheduler/report_figure.h"

namespace rheo::report {

// A run whose dt changed on the way (a retry at a smaller dt, "retry"; dt
// "auto" halved during the run, "dt_halved"; a resume at another dt,
// "dt_change": notes of docs/result.md) did not run at one dt, so a point
// with such a run is compared with nothing.
bool dt_changed(const Point& p);

struct DtCheck {
  const Point* point = nullptr;      // the pooled point at dt
  const Point* reference = nullptr;  // the same point at the smallest dt
  std::string observable;
  double difference = 0.0, difference_err = 0.0;  // relative to the reference's mean; NaN when that is 0
  int paired = 0;                                  // seeds run at both dt
  double paired_difference = 0.0, paired_err = 0.0;  // NaN when paired < 2
  double correlation = 0.0;                          // NaN when paired < 3 or a level does not vary
  double bias_bound = 0.0;  // the dt rule's bound on sigma's bias at the point's dt (dt_bias_bound)
};

// The checks of every observable that both the point and its reference
// have, for every point of `pooled` that has the same phi, rate, N, model and
// initial file as another at a smaller dt. Order: (phi, rate), dt from the
// largest, observables by name. The result points into `pooled`, which must
// outlive it. Points with dt_changed() are left out, and *left_out counts
// those that had a family to be compared in.
std::vector<DtCheck> dt_checks(const std::vector<Point>& pooled, std::size_t* left_out = nullptr);
std::vector<DtCheck> dt_checks(std::vector<Point>&&, std::size_t* = nullptr) = delete;  // would dangle

// dt_checks.csv: phi, rate, n, mu, dt, runs, dt_ref, runs_ref, observable,
// difference, difference_err, paired, paired_difference, paired_err,
// correlation, dt_bias_bound (sigma's, on every observable's row; empty
// where not known).
std::string dt_checks_csv(const std::vector<DtCheck>& checks);

}  // namespace rheo::report
