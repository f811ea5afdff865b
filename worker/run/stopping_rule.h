#pragma once
// The stopping rule (docs/result.md "How a run ends", docs/accuracy.md "The
// stopping rule"), in one place: the runner applies it, the scheduler's cost
// model (scheduler/cost_model.h) predicts the strain it costs, and
// worker/bench/bench_stopping_rule.cpp measured its choices.
//
// A job converges when the error of mean sigma from batch_means_t
// (worker/analysis/steady_state.h: batches of 6 tau, at least 10 of them, a
// Student-t half-width at the confidence level every result reports) is at
// most run.rel_error of the mean. Checking that after every sample is
// optional stopping: the error estimate of a short series scatters
// (~1/sqrt(2 (B - 1)) with B batches), and a run that looks after every
// sample stops on the first low fluctuation. So the rule is only checked at
// sample counts that grow geometrically, by about 1/kCheckDivisor each time;
// the batch floor keeps the shortest run at about min_batches x batch_tau x
// tau samples (n_eff ~ 30), instead of the n_eff >= 100 and 256 samples the
// blocking estimator needed before.

#include <algorithm>
#include <cstddef>

#include "worker/analysis/steady_state.h"

namespace rheo::stopping {

// The first check point, in samples of the whole series.
constexpr std::size_t kFirstCheck = 16;
// Each check point is the previous one plus max(1, previous / kCheckDivisor).
constexpr std::size_t kCheckDivisor = 10;

// Whether the rule is checked when the series holds n samples: n is one of
// kFirstCheck, c + max(1, c / divisor), ... (integer arithmetic, so the same
// on every machine; about 7 checks per doubling at divisor 10).
inline bool is_check_point(std::size_t n, std::size_t divisor = kCheckDivisor) {
  std::size_t c = kFirstCheck;
  while (c < n) c += divisor > 0 ? std::max<std::size_t>(1, c / divisor) : 1;
  return c == n;
}

// The criterion at a check point: enough batches, and the half-width of mean
// sigma within the relative target.
inline bool target_met(const analysis::TBatchMeansResult& sigma, double rel_error) {
  return sigma.enough && sigma.mean != 0.0 && sigma.stderr_ <= rel_error * (sigma.mean < 0 ? -sigma.mean : sigma.mean);
}

}  // namespace rheo::stopping
