#include "scheduler/plan_pooled.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "common/stopping_rule.h"
#include "common/student_t.h"
#include "scheduler/report.h"
#include "scheduler/report_replicas.h"

namespace rheo {

double pooled_error_at(double scatter, double own, int k) {
  const double internal = own / std::sqrt(static_cast<double>(k));
  if (k < 2) return internal;
  const double t = student_t_quantile(0.5 * (1.0 + stopping::kErrorConfidence), k - 1);
  return std::max(internal, t * scatter / std::sqrt(static_cast<double>(k)));
}

int runs_for(double scatter, double own, double target) {
  // The expected error falls with k (t_{k-1} / sqrt(k) does), so the first k
  // at or below the target is found by doubling, then bisection.
  if (pooled_error_at(scatter, own, 2) <= target) return 2;
  int lo = 2, hi = 4;
  while (pooled_error_at(scatter, own, hi) > target) {
    if (hi >= kMaxForecastRuns) return 0;
    lo = hi;
    hi = std::min(2 * hi, kMaxForecastRuns);
  }
  while (hi - lo > 1) {
    const int mid = lo + (hi - lo) / 2;
    (pooled_error_at(scatter, own, mid) <= target ? hi : lo) = mid;
  }
  return hi;
}

std::vector<PooledForecast> forecast_pooled(const std::vector<report::Point>& pooled,
                                            const std::vector<JobSpec>& planned, const std::vector<bool>& will_run,
                                            double target) {
  std::vector<report::Point> planned_points;
  for (const JobSpec& j : planned) planned_points.push_back(report::point_of_job(j));
  std::vector<PooledForecast> out;
  for (const report::Point& p : pooled) {
    if (p.runs.size() < 2) continue;
    // The runs the report pools for sigma, and the pooled error it gives them.
    const std::vector<Estimate> est = report::run_estimates(p.runs, "sigma");
    if (est.size() < 2) continue;
    const report::Pooled now = report::pool_runs(est);
    const double m = now.estimate.mean;
    if (!(m > 0.0)) continue;
    std::set<std::uint64_t> seeds;
    for (const report::Point& r : p.runs) seeds.insert(r.seed);
    bool in_plan = false;
    std::set<std::uint64_t> fresh;  // a seed planned twice counts once
    for (std::size_t i = 0; i < planned.size(); ++i) {
      if (!report::pools_with(planned_points[i], p)) continue;
      in_plan = true;
      if (will_run[i] && !seeds.count(planned[i].seed)) fresh.insert(planned[i].seed);
    }
    if (!in_plan) continue;
    PooledForecast f;
    f.point = &p;
    f.stored = static_cast<int>(est.size());
    f.planned = static_cast<int>(fresh.size());
    const double k = static_cast<double>(est.size());
    double ss = 0.0, e2 = 0.0;
    for (const Estimate& e : est) ss += (e.mean - m) * (e.mean - m), e2 += e.stderr_ * e.stderr_;
    f.scatter = std::sqrt(ss / (k - 1.0)) / m;
    f.own = std::sqrt(e2 / k) / m;
    f.now = now.estimate.stderr_ / m;
    f.forecast = pooled_error_at(f.scatter, f.own, f.stored + f.planned);
    if (target > 0.0) f.needed = runs_for(f.scatter, f.own, target);
    out.push_back(f);
  }
  return out;
}

}  // namespace rheo
