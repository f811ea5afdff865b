#pragma once
// The stopping rule (docs/result.md "How a run ends", docs/accuracy.md "The
// stopping rule"), in one place: the runner applies it, the scheduler's cost
// model (scheduler/cost_model.h) predicts the strain it costs, and
// worker/bench/bench_stopping_rule.cpp measured its choices. The criterion
// itself, on the estimator's result, is worker/run/stopping_criterion.h.
//
// A job converges when the error of mean sigma from batch_means_t
// (worker/analysis/steady_state.h: batches of 8 tau, at least 10 of them, a
// Student-t half-width at the confidence level every result reports) is at
// most run.rel_error of the mean. Checking that after every sample is
// optional stopping: the error estimate of a short series scatters
// (~1/sqrt(2 (B - 1)) with B batches), and a run that looks after every
// sample stops on the first low fluctuation. So the rule is only checked at
// sample counts that grow geometrically, by about 1/kCheckDivisor each time;
// the batch floor keeps the shortest run at about min_batches x batch_tau x
// tau samples (n_eff ~ 30), instead of the n_eff >= 100 and 256 samples the
// blocking estimator needed before.
//
// The planned rule (run.stopping "planned") looks once: at the first check
// point with enough batches, a run whose error is already within its target
// converges; any other gets its end fixed there, at the steady samples that
// error says the target needs (planned_steady_samples below), and runs to
// it without looking again (status planned_length). Checked at points 10 %
// apart, the sequential rule stops on the first quiet stretch where the
// stress comes in bursts, where a low mean and a low error estimate come
// together: replayed on the eight long runs at phi 0.79, rate 1e-5, its
// 10 % stops claim an error about 1.7x too small, the planned ones are
// calibrated at 12 % more strain (docs/accuracy.md, "The stopping rule
// replayed on long runs").

#include <algorithm>
#include <cmath>
#include <cstddef>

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

// The estimator behind every reported stderr (worker/analysis/steady_state.h, batch_means_t).
// Coverage of mean +- stderr: that of +-1 standard deviation of a Gaussian,
// erf(1 / sqrt 2), so that for long series stderr is the usual standard error.
constexpr double kErrorConfidence = 0.68268949213708590;

// The batch rule; the defaults are the ones every result uses, chosen by
// worker/bench/bench_stopping_rule.cpp (docs/accuracy.md, "The stopping rule").
struct BatchRule {
  // Batch length in units of the integrated autocorrelation time tau.
  double batch_tau = 8.0;
  // Fewer batches than this: the error is reported (from as many batches as
  // fit, at least 2) but flagged short, and a run cannot converge on it.
  std::size_t min_batches = 10;
  // More would only shorten the batches: the extra precision of the error
  // bar is small (t_31 is within 2 % of the Gaussian quantile).
  std::size_t max_batches = 32;
  // Divide the batch-means variance by 1 - B/(B-1) tau / b, its expected
  // shortfall for batches of length b when the correlation decays
  // exponentially (worker/analysis/steady_state.cpp), so that short batches are not
  // optimistic.
  bool bias_correction = true;
};

// The planned rule's end: C (error / target)^2 as many steady samples as
// gave the first estimate (error > target), at least one more, at most
// `cap`. Compared in double first, so that an error against a near-zero
// mean cannot overflow the count. C = kPlanFactor, chosen by
// worker/bench/bench_stopping_replay.cpp (C = 1.3 cost 10 % more strain and
// was no better calibrated: <z^2> 1.39 against 1.26).
constexpr double kPlanFactor = 1.0;
inline std::size_t planned_steady_samples(std::size_t steady, double rel_error, double target, std::size_t cap,
                                          double factor = kPlanFactor) {
  const double want = std::ceil(static_cast<double>(steady) * factor * (rel_error / target) * (rel_error / target));
  if (!(want < static_cast<double>(cap))) return cap;
  return std::max(steady + 1, static_cast<std::size_t>(want));
}

}  // namespace rheo::stopping
