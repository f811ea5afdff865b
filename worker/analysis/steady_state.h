#pragma once
// Steady-state statistics of a sampled scalar series (docs/model.md "Steady state
// and error"): where the transient ends, and the standard error of the mean
// of what follows when successive samples are correlated. Pure functions of
// the series: no I/O, no engine, no wall time, so a stopping rule built on
// them is deterministic.
//
//  - mser_truncation: MSER-5 (White 1997; White, Cobb & Spratt 2000). The
//    series is cut into batches of 5; the truncation d (in batches) minimises
//        MSER(d) = sum_{j>=d} (Z_j - Zbar_d)^2 / (m - d)^2 ,
//    m the number of batches, Zbar_d the mean of batches d..m-1, i.e. the
//    squared standard error of the truncated mean under an independence
//    assumption. The search honours a minimum start index (the minimum
//    transient strain) and, as usual, only looks at the first half of what
//    lies after it: a minimum in the second half means "not enough data", and
//    the truncation is then put at the half-way point.
//  - blocking: Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989). Pairs of
//    neighbouring samples are averaged, level after level; at level k the
//    n_k = n / 2^k block means give the estimate c0_k / (n_k - 1) of the
//    variance of the mean, which rises with k until the blocks are longer
//    than the correlation time and then stays on a plateau. The plateau is
//    chosen by the "M test" of Jonsson, Phys. Rev. E 98, 043304 (2018): the
//    first level k at which M_k = sum_{j>=k} n_j (gamma_j / s2_j)^2 (gamma_j
//    the lag-1 autocovariance, s2_j the variance of the level-j series) is
//    below the 99 % quantile of chi^2 with (levels - k) degrees of freedom,
//    i.e. the blocked series at k and above show no lag-1 correlation.
//    At that first decorrelated level the estimate is still low by a term
//    ~ 1/(block length) (10-30 % for AR(1) series of a few thousand samples,
//    measured in tests/unit/test_steady_state.cpp), so the reported stderr is
//    the Richardson extrapolation sqrt(max(2 s_{k+1}^2 - s_k^2, s_{k+1}^2))
//    over levels k and k+1. That is the plateau rule.
//  - n_eff = var(x) / stderr^2: how many independent samples the mean is worth.
//  - batch_means: the classical cross-check with a fixed number of batches.
//  - integrated_autocorrelation_time: tau = max over W of the running sum
//    1/2 + sum_{t=1}^{W} rho(t), W up to a bound the caller sets. Not
//    Sokal's window (the smallest W >= 5 tau(W)): the shear stress
//    decorrelates in two stages, a fast drop and a slow tail, and that window
//    closes after the fast one (at phi 0.80, rate 1e-4, N 2500 it gave tau
//    3.75 samples where the stress takes 12: docs/accuracy.md). The mean of
//    n samples is worth n / (2 tau) independent ones.
//  - batch_means_t: the estimator of every reported error (docs/accuracy.md,
//    "The stopping rule"). Non-overlapping batch means, the batch length
//    chosen from the data (BatchRule::batch_tau x tau), between
//    BatchRule::min_batches and max_batches batches, the batch variance
//    corrected for its expected shortfall at that batch length, and the
//    half-width t_{B-1}((1 + kErrorConfidence) / 2) sd(batch means) /
//    sqrt(B): with B batches the error estimate itself scatters by
//    ~1/sqrt(2 (B - 1)), and the Student-t quantile pays for that, so that
//    mean +- stderr covers the true mean with probability kErrorConfidence
//    also at n_eff of 20-40, where blocking is optimistic.

#include <cstddef>
#include <vector>

#include "common/result.h"
#include "common/stopping_rule.h"

namespace rheo::analysis {

struct BlockingLevel {
  std::size_t n = 0;      // block means at this level
  double stderr_ = 0.0;   // sqrt(c0 / (n - 1)), c0 = (1/n) sum (x - mean)^2
  double stderr_err = 0.0;  // its own scatter, stderr / sqrt(2 (n - 1))
};

struct BlockingResult {
  double mean = 0.0;
  double stderr_ = 0.0;
  double n_eff = 0.0;           // var(x) / stderr^2 (var with 1/(n-1))
  std::size_t level = 0;        // chosen plateau level (k + 1 above)
  bool plateau = false;         // false: no level k with k + 1 usable
                                // (>= kMinBlocks blocks) passed the M test;
                                // stderr is then the largest level estimate
                                // (conservative) and the series is too short
  std::vector<BlockingLevel> levels;
};

// Levels with fewer block means than this are not used (their variance
// estimate is too noisy to stand for a plateau).
constexpr std::size_t kMinBlocks = 4;

// Needs n >= 2 * kMinBlocks samples; fewer give plateau = false, stderr 0.
BlockingResult blocking(const double* x, std::size_t n);
inline BlockingResult blocking(const std::vector<double>& x) { return blocking(x.data(), x.size()); }

struct BatchMeansResult {
  double mean = 0.0;
  double stderr_ = 0.0;  // sd(batch means) / sqrt(batches)
  std::size_t batches = 0;
};
// Drops the n % batches oldest samples so every batch has the same length.
BatchMeansResult batch_means(const double* x, std::size_t n, std::size_t batches = 20);

// The estimator's confidence level and batch rule are the stopping rule's
// (common/stopping_rule.h), shared with the scheduler's cost model.
using stopping::BatchRule;
using stopping::kErrorConfidence;

struct AutocorrelationTime {
  double tau = 0.5;         // in samples; 0.5 for uncorrelated samples
  std::size_t window = 0;   // W
  bool windowed = false;    // false: n < 2
};
AutocorrelationTime integrated_autocorrelation_time(const double* x, std::size_t n, std::size_t max_window);

struct TBatchMeansResult {
  double mean = 0.0;
  double stderr_ = 0.0;        // the half-width at kErrorConfidence (Student t)
  double plain_stderr = 0.0;   // sd(batch means) / sqrt(B)
  double n_eff = 0.0;          // var(x) / plain_stderr^2
  double tau = 0.5;            // integrated autocorrelation time, samples
  std::size_t batches = 0;     // B
  std::size_t batch_length = 0;
  bool enough = false;         // B >= rule.min_batches batches of batch_tau tau fit
};
// Needs n >= 2 (fewer: batches = 0, stderr 0). The mean is that of all n
// samples; the batches leave out the n % B oldest so all have one length.
TBatchMeansResult batch_means_t(const double* x, std::size_t n, const BatchRule& rule = {});
inline TBatchMeansResult batch_means_t(const std::vector<double>& x, const BatchRule& rule = {}) {
  return batch_means_t(x.data(), x.size(), rule);
}

struct MserResult {
  std::size_t start = 0;  // index of the first steady sample
  bool at_limit = false;  // minimum fell at the end of the search window
                          // (transient may not be over yet)
};
// Truncation of x[0, n) by MSER-`batch` (5 by default, 1 for plain MSER),
// never before min_start.
MserResult mser_truncation(const double* x, std::size_t n, std::size_t min_start, std::size_t batch = 5);

// Estimate of a plain mean: batch_means_t on x.
Estimate estimate_mean(const double* x, std::size_t n);

// Estimate of a smooth function f of several means (ratios, square roots) by
// the delta method: `value` = f(means), `linearized` the series
// sum_k (df/dm_k) (x_k,i - m_k). Its batch_means_t stderr is the stderr of f, with
// the correlations between the x_k and in time both accounted for; n_eff is
// var(linearized) / stderr^2.
Estimate estimate_linearized(double value, const std::vector<double>& linearized);

// (mean(a) / mean(b))^power by the delta method above, with the linearized
// series power r^(power-1) (a_i - r b_i) / mean(b), r = mean(a) / mean(b).
// b == nullptr stands for b_i = 1 (so power 0.5 gives sqrt of a mean). The
// mean is the ratio of means, not the mean of per-sample ratios: the latter
// is biased when b fluctuates. Needs r > 0 when power != 1; otherwise the
// estimate comes back non-finite and the caller leaves it out.
Estimate estimate_ratio(const double* a, const double* b, std::size_t n, double power = 1.0);

// Upper 99 % quantile of chi^2 with `dof` degrees of freedom (Wilson-Hilferty;
// within 1 % of the exact value for dof >= 1).
double chi2_quantile_99(std::size_t dof);

}  // namespace rheo::analysis
