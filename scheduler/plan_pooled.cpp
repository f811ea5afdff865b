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
                                            const std::vector<JobSpec>& planned, double target) {
  std::vector<PooledForecast> out;
  for (const report::Point& p : pooled) {
    const std::vector<report::Point> one = {p};
    const std::vector<report::Point>& runs = p.runs.empty() ? one : p.runs;
    std::vector<double> level, rel;
    std::set<std::uint64_t> seeds;
    for (const report::Point& r : runs) {
      seeds.insert(r.seed);
      const auto it = r.observables.find("sigma");
      if (it == r.observables.end() || !(it->second.mean > 0.0)) continue;
      level.push_back(it->second.mean);
      rel.push_back(it->second.stderr_ / it->second.mean);
    }
    if (level.size() < 2) continue;
    bool in_plan = false;
    std::set<std::uint64_t> fresh;  // planned seeds the point has not run (a job planned twice counts once)
    for (const JobSpec& j : planned) {
      if (!report::pools_with(report::point_of_job(j), p)) continue;
      in_plan = true;
      if (!seeds.count(j.seed)) fresh.insert(j.seed);
    }
    if (!in_plan) continue;
    PooledForecast f;
    f.point = &p;
    f.stored = static_cast<int>(level.size());
    f.planned = static_cast<int>(fresh.size());
    const double k = static_cast<double>(level.size());
    double mean = 0.0, own = 0.0;
    for (std::size_t i = 0; i < level.size(); ++i) mean += level[i], own += rel[i];
    mean /= k;
    double ss = 0.0;
    for (double x : level) ss += (x - mean) * (x - mean);
    f.scatter = std::sqrt(ss / (k - 1.0)) / mean;
    f.own = own / k;
    std::vector<Estimate> est;
    for (std::size_t i = 0; i < level.size(); ++i) est.push_back({level[i], rel[i] * level[i], 0.0});
    const report::Pooled now = report::pool_runs(est);
    f.now = now.estimate.stderr_ / now.estimate.mean;
    f.forecast = pooled_error_at(f.scatter, f.own, f.stored + f.planned);
    if (target > 0.0) f.needed = runs_for(f.scatter, f.own, target);
    out.push_back(f);
  }
  return out;
}

}  // namespace rheo
