#pragma once
// The stopping rule's criterion (common/stopping_rule.h) on the estimator's
// result: enough batches, and the half-width of mean sigma within the
// relative target. The runner applies it at the rule's check points.

#include "worker/analysis/steady_state.h"

namespace rheo::stopping {

// The criterion at a check point: enough batches, and the half-width of mean
// sigma within the relative target.
inline bool target_met(const analysis::TBatchMeansResult& sigma, double rel_error) {
  return sigma.enough && sigma.mean != 0.0 && sigma.stderr_ <= rel_error * (sigma.mean < 0 ? -sigma.mean : sigma.mean);
}

}  // namespace rheo::stopping
