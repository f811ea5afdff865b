#pragma once
// Independent runs of one point, pooled. A sweep's seed axis (--seeds,
// scheduler/grid.h) runs every (phi, rate) point from several random
// preparations. Where runs can hold a level for longer than they last (the
// thickening regime, docs/accuracy.md), one run's error bar is the error of
// that run's mean, not of the point's; the scatter between runs says which.
// The report draws one point per pooled group and tabulates the check
// (docs/report.md, "Independent runs"). No I/O.
//
// Pooling, per observable, of k runs with means x_i and errors e_i:
//   mean      the plain mean over runs (each run is one sample of the
//             preparations; weighting by 1/e_i^2 would favour the runs whose
//             level gives the smaller error)
//   internal  sqrt(sum e_i^2) / k: the mean's error if the runs agree
//   external  t_{k-1}((1 + 0.6827) / 2) sd(x_i) / sqrt(k): the mean's error
//             from their scatter, with the Student-t factor that makes
//             mean +- error cover the truth with the 0.6827 every run's
//             error has (docs/result.md, "Errors"); 1.84 at k = 2, 1.32 at
//             3, 1.08 at 8
//   error     max(internal, external): never below what the runs report,
//             larger when they disagree
//   chi2      sum ((x_i - m_w) / e_i)^2 about the 1/e^2-weighted mean m_w,
//             on k - 1 degrees of freedom, and its p-value: below 0.01 the
//             runs disagree beyond their own error bars. Not known (NaN)
//             for one run, or when a run has no error.

#include <string>
#include <vector>

#include "common/result.h"
#include "scheduler/report_figure.h"

namespace rheo::report {

// p_value below this: the runs disagree (the report's table says so).
inline constexpr double kDisagreeP = 0.01;

struct Pooled {
  Estimate estimate;      // mean, error (as above), n_eff summed over runs
  double internal = 0.0;
  double external = 0.0;  // 0 for one run
  double chi2 = 0.0;      // NaN when not known (above)
  int dof = 0;            // k - 1
  double p_value = 0.0;   // NaN when not known
  int runs = 0;
  bool disagree() const;  // p_value < kDisagreeP (false when not known)
};

// Throws std::invalid_argument for an empty list.
Pooled pool_runs(const std::vector<Estimate>& runs);


// The points with those of one group pooled into one: a group is the points
// with the same phi, rate, N, model (mu, k_n, k_t, gamma_n, zeta), dt asked
// for and initial-state file; run budgets, observables and seed may differ.
// Two runs of a group with the same seed are one trajectory to different
// lengths, not independent: the one whose sigma has the larger n_eff is kept
// (ties: the smaller job id), and *left_out counts the others.
// A pooled point carries its runs in `runs` (seed order), every observable
// pooled over the runs that have it, each function pooled bin by bin when
// all its runs share the bins (else the first run's), the first run's
// notes and snapshot, and status converged only when every run converged,
// planned_length when every run ended by the rule, else budget_exhausted.
// Points of one run come back as they were. Order: (phi, rate), the larger
// dt first, then the input order of each group's first point.
std::vector<Point> pool_replicas(const std::vector<Point>& points, std::size_t* left_out = nullptr);

// True when a and b are of one group (above).
bool pools_with(const Point& a, const Point& b);

// The estimates of observable `name` of those of `runs` that have it, in order.
std::vector<Estimate> run_estimates(const std::vector<Point>& runs, const std::string& name);

// The runs a point stands for: its pooled runs, or 1 for a point of one run.
std::size_t run_count(const Point& p);

// True when some point of `pooled` has more than one run.
bool has_replicas(const std::vector<Point>& pooled);

// The dt rule's bound on the relative bias of sigma at a point's dt
// (common/dt_rule.h bias_bound): beside a pooled error it says whether dt
// is small enough for what the runs together resolve.
double dt_bias_bound(const Point& p);

// replicas.csv: one row per pooled point with more than one run: phi, rate,
// n, mu, k_n, k_t, gamma_n, zeta, dt, dt_bias_bound, runs, seeds (space-separated), then
// for every observable NAME, NAME_err, NAME_internal, NAME_external,
// NAME_chi2, NAME_dof, NAME_p (chi2 and p empty when not known).
std::string replicas_csv(const std::vector<Point>& pooled);

}  // namespace rheo::report
