#include "worker/analysis/steady_state.h"

#include <algorithm>
#include <cmath>

#include "common/student_t.h"

namespace rheo::analysis {

namespace {

double mean_of(const double* x, std::size_t n) {
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += x[i];
  return s / static_cast<double>(n);
}

// Sample variance with 1/(n-1).
double variance_of(const double* x, std::size_t n, double m) {
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += (x[i] - m) * (x[i] - m);
  return n > 1 ? s / static_cast<double>(n - 1) : 0.0;
}

}  // namespace

double chi2_quantile_99(std::size_t dof) {
  // Wilson & Hilferty (1931): (X/k)^(1/3) is nearly normal with mean
  // 1 - 2/(9k) and variance 2/(9k); z_0.99 = 2.3263479.
  const double k = static_cast<double>(dof);
  const double a = 2.0 / (9.0 * k);
  const double c = 1.0 - a + 2.3263479 * std::sqrt(a);
  return k * c * c * c;
}

BlockingResult blocking(const double* x, std::size_t n) {
  BlockingResult r;
  if (n == 0) return r;
  r.mean = mean_of(x, n);
  const double var = variance_of(x, n, r.mean);
  if (n < 2 * kMinBlocks) return r;

  // Level k holds the block means of 2^k consecutive samples (an odd last
  // element is dropped, as in Flyvbjerg & Petersen).
  std::vector<double> cur(x, x + n);
  std::vector<double> ratio2_times_n;  // n_j (gamma_j / s2_j)^2 per level
  while (cur.size() >= 2) {
    const std::size_t m = cur.size();
    const double mu = mean_of(cur.data(), m);
    double s2 = 0.0, gamma = 0.0;
    for (std::size_t i = 0; i < m; ++i) s2 += (cur[i] - mu) * (cur[i] - mu);
    for (std::size_t i = 0; i + 1 < m; ++i) gamma += (cur[i] - mu) * (cur[i + 1] - mu);
    s2 /= static_cast<double>(m);
    gamma /= static_cast<double>(m);
    BlockingLevel lvl;
    lvl.n = m;
    lvl.stderr_ = std::sqrt(s2 / static_cast<double>(m - 1));
    lvl.stderr_err = lvl.stderr_ / std::sqrt(2.0 * static_cast<double>(m - 1));
    r.levels.push_back(lvl);
    ratio2_times_n.push_back(s2 > 0.0 ? static_cast<double>(m) * (gamma / s2) * (gamma / s2) : 0.0);

    std::vector<double> next(m / 2);
    for (std::size_t i = 0; i < next.size(); ++i) next[i] = 0.5 * (cur[2 * i] + cur[2 * i + 1]);
    cur.swap(next);
  }

  // M test (Jonsson 2018): M_k = sum_{j >= k} n_j (gamma_j/s2_j)^2 ~ chi^2
  // with (levels - k) dof once the level-k blocks are uncorrelated.
  const std::size_t L = r.levels.size();
  std::vector<double> M(L + 1, 0.0);
  for (std::size_t k = L; k-- > 0;) M[k] = M[k + 1] + ratio2_times_n[k];
  std::size_t usable = 0;  // levels with at least kMinBlocks block means
  while (usable < L && r.levels[usable].n >= kMinBlocks) ++usable;
  std::size_t first = usable;  // first decorrelated level
  for (std::size_t k = 0; k < usable; ++k)
    if (M[k] < chi2_quantile_99(L - k)) {
      first = k;
      break;
    }
  if (first + 1 < usable) {
    // Bias correction: with block length b the estimate is low by a term
    // proportional to 1/b (the sum of k rho_k over the block), which at the
    // first decorrelated level is still 10-30 % for an AR(1) series. The
    // one-step Richardson extrapolation 2 s_{k+1}^2 - s_k^2 cancels it; it is
    // floored at s_{k+1}^2 so noise can only make the result more cautious.
    const double a = r.levels[first].stderr_, b = r.levels[first + 1].stderr_;
    r.level = first + 1;
    r.plateau = true;
    r.stderr_ = std::sqrt(std::max(2.0 * b * b - a * a, b * b));
  } else {
    // No decorrelated level with one to spare: report the largest estimate
    // among the usable levels (conservative) and flag the series as short.
    for (std::size_t k = 0; k < usable; ++k)
      if (r.levels[k].stderr_ >= r.levels[r.level].stderr_) r.level = k;
    r.stderr_ = r.levels[r.level].stderr_;
  }
  r.n_eff = r.stderr_ > 0.0 ? var / (r.stderr_ * r.stderr_) : static_cast<double>(n);
  return r;
}

BatchMeansResult batch_means(const double* x, std::size_t n, std::size_t batches) {
  BatchMeansResult r;
  if (batches < 2 || n < batches) return r;
  const std::size_t len = n / batches, skip = n % batches;
  std::vector<double> b(batches);
  for (std::size_t k = 0; k < batches; ++k) b[k] = mean_of(x + skip + k * len, len);
  r.batches = batches;
  r.mean = mean_of(b.data(), batches);
  r.stderr_ = std::sqrt(variance_of(b.data(), batches, r.mean) / static_cast<double>(batches));
  return r;
}

AutocorrelationTime integrated_autocorrelation_time(const double* x, std::size_t n, std::size_t max_window) {
  AutocorrelationTime r;
  if (n < 2) return r;
  const double m = mean_of(x, n);
  double c0 = 0.0;
  for (std::size_t i = 0; i < n; ++i) c0 += (x[i] - m) * (x[i] - m);
  r.windowed = true;
  if (!(c0 > 0.0)) return r;  // constant: no correlation to measure
  // The largest running sum tau(W) over the allowed windows: a stress series
  // decorrelates in two stages (a fast drop, then a slow tail), and a window
  // cut where the fast part has died (Sokal's W >= 5 tau(W)) misses the tail
  // and is optimistic (docs/accuracy.md, "The stopping rule").
  const std::size_t w_max = std::min(max_window, n - 1);
  double tau = 0.5;
  for (std::size_t w = 1; w <= w_max; ++w) {
    double c = 0.0;
    for (std::size_t i = 0; i + w < n; ++i) c += (x[i] - m) * (x[i + w] - m);
    tau += c / c0;
    if (tau > r.tau) {
      r.tau = tau;
      r.window = w;
    }
  }
  return r;
}

TBatchMeansResult batch_means_t(const double* x, std::size_t n, const BatchRule& rule) {
  TBatchMeansResult r;
  if (n == 0) return r;
  r.mean = mean_of(x, n);
  if (n < 2) return r;
  // Windows up to the longest batch that still leaves min_batches of them:
  // a longer correlation could not be resolved anyway.
  const std::size_t min_b = std::max<std::size_t>(2, rule.min_batches);
  const AutocorrelationTime a = integrated_autocorrelation_time(x, n, std::max<std::size_t>(1, n / min_b));
  r.tau = a.tau;
  const auto len = static_cast<std::size_t>(std::max(1.0, std::ceil(rule.batch_tau * a.tau)));
  const std::size_t fit = n / len;
  r.batches = std::max<std::size_t>(2, std::min(rule.max_batches, fit));
  r.batch_length = n / r.batches;
  const std::size_t skip = n % r.batches;
  std::vector<double> b(r.batches);
  for (std::size_t k = 0; k < r.batches; ++k) b[k] = mean_of(x + skip + k * r.batch_length, r.batch_length);
  double var_b = variance_of(b.data(), r.batches, mean_of(b.data(), r.batches));
  if (rule.bias_correction) {
    // Batch means of length b from a series with autocorrelation rho(t):
    // var(batch mean) = (2 tau var / b) (1 - kappa / (tau b)), kappa =
    // sum_t t rho(t), and, the batch means being nearly independent, E[s^2]
    // / B falls short of the variance of the mean by the factor
    // 1 - B/(B-1) kappa / (tau b). The measured kappa is dominated by the
    // noise of rho(t) at large t, so kappa = tau^2 is used, its value for an
    // exponential decay (and more than it for a fast drop with a slow tail:
    // cautious). The factor is floored at 1/2.
    const double B = static_cast<double>(r.batches), len_b = static_cast<double>(r.batch_length);
    const double f = 1.0 - B / (B - 1.0) * a.tau / len_b;
    var_b /= std::max(0.5, f);
  }
  r.plain_stderr = std::sqrt(var_b / static_cast<double>(r.batches));
  const double q = student_t_quantile(0.5 * (1.0 + kErrorConfidence), static_cast<double>(r.batches - 1));
  r.stderr_ = q * r.plain_stderr;
  const double var = variance_of(x, n, r.mean);
  r.n_eff = r.plain_stderr > 0.0 ? var / (r.plain_stderr * r.plain_stderr) : static_cast<double>(n);
  r.enough = a.windowed && fit >= min_b;
  return r;
}

MserResult mser_truncation(const double* x, std::size_t n, std::size_t min_start, std::size_t batch) {
  MserResult r;
  r.start = std::min(min_start, n);
  if (batch == 0) batch = 1;
  const std::size_t m = n > min_start ? (n - min_start) / batch : 0;  // whole batches
  if (m < 2) {
    r.at_limit = true;
    return r;
  }
  std::vector<double> z(m);
  for (std::size_t j = 0; j < m; ++j) z[j] = mean_of(x + min_start + j * batch, batch);
  // Shift by the overall mean before summing squares: stresses of 1e-5 with
  // fluctuations of 1e-7 would otherwise lose digits to cancellation.
  const double shift = mean_of(z.data(), m);
  for (double& v : z) v -= shift;

  // Suffix sums give MSER(d) for every d in O(m).
  std::vector<double> s1(m + 1, 0.0), s2(m + 1, 0.0);
  for (std::size_t j = m; j-- > 0;) {
    s1[j] = s1[j + 1] + z[j];
    s2[j] = s2[j + 1] + z[j] * z[j];
  }
  const std::size_t d_max = m / 2;
  std::size_t best = 0;
  double best_val = 0.0;
  for (std::size_t d = 0; d <= d_max; ++d) {
    const double cnt = static_cast<double>(m - d);
    const double ss = std::max(0.0, s2[d] - s1[d] * s1[d] / cnt);
    const double val = ss / (cnt * cnt);
    if (d == 0 || val < best_val) {
      best = d;
      best_val = val;
    }
  }
  r.start = min_start + best * batch;
  r.at_limit = best == d_max;
  return r;
}

Estimate estimate_mean(const double* x, std::size_t n) {
  const TBatchMeansResult b = batch_means_t(x, n);
  return {b.mean, b.stderr_, b.n_eff};
}

Estimate estimate_linearized(double value, const std::vector<double>& linearized) {
  const TBatchMeansResult b = batch_means_t(linearized);
  return {value, b.stderr_, b.n_eff};
}

Estimate estimate_ratio(const double* a, const double* b, std::size_t n, double power) {
  if (n == 0) return {};
  const double ma = mean_of(a, n), mb = b ? mean_of(b, n) : 1.0;
  const double r = ma / mb;
  const double value = power == 1.0 ? r : std::pow(r, power);
  const double scale = (power == 1.0 ? 1.0 : power * std::pow(r, power - 1.0)) / mb;
  std::vector<double> lin(n);
  for (std::size_t i = 0; i < n; ++i) lin[i] = scale * (a[i] - r * (b ? b[i] : 1.0));
  return estimate_linearized(value, lin);
}

}  // namespace rheo::analysis
