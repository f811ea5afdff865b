#pragma once
// The stopping rule's criterion (common/stopping_rule.h) on the estimator's
// result: enough batches, and the half-width of mean sigma within the
// relative target; and the planned rule's one look. The runner applies them
// at the rule's check points, the stopping benches on their series.

#include <cmath>
#include <cstddef>

#include "common/stopping_rule.h"
#include "worker/analysis/steady_state.h"

namespace rheo::stopping {

// The criterion at a check point: enough batches, and the half-width of mean
// sigma within the relative target.
inline bool target_met(const analysis::TBatchMeansResult& sigma, double rel_error) {
  return sigma.enough && sigma.mean != 0.0 && sigma.stderr_ <= rel_error * (sigma.mean < 0 ? -sigma.mean : sigma.mean);
}

// Whether the rule may decide on this estimate: enough batches, and a finite
// relative error (a mean of 0, a non-finite error never decide).
inline bool decidable(const analysis::TBatchMeansResult& sigma) {
  return sigma.enough && sigma.mean != 0.0 && std::isfinite(sigma.stderr_ / sigma.mean);
}

// The planned rule's one look (common/stopping_rule.h), on the first
// decidable estimate (decidable() above), from `steady` samples: 0 when the target is met there
// (the run converges), else the steady samples the run ends at.
inline std::size_t planned_first_look(const analysis::TBatchMeansResult& sigma, std::size_t steady, double rel_error,
                                      std::size_t cap, double factor = kPlanFactor) {
  if (target_met(sigma, rel_error)) return 0;
  return planned_steady_samples(steady, sigma.stderr_ / std::fabs(sigma.mean), rel_error, cap, factor);
}

}  // namespace rheo::stopping
