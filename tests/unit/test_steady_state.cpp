// Steady-state statistics (worker/analysis/steady_state.h) against series whose
// answers are known exactly.
//
// The reference is the stationary AR(1) process x_t = rho x_{t-1} +
// sqrt(1 - rho^2) e_t (unit variance, lag-k correlation rho^k). The variance of
// the mean of n samples is exactly
//     V = (1/n) [1 + 2 sum_{k=1}^{n-1} (1 - k/n) rho^k]  ~  (1/n) (1+rho)/(1-rho),
// so an error estimate can be checked over many independent replicas: the
// average of stderr^2 must be V (not optimistic, not inflated), and the
// interval mean +- 1.96 stderr must cover the true mean 0 about 95 % of the
// time.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "worker/analysis/steady_state.h"

using namespace rheo::analysis;

namespace {

std::vector<double> ar1(std::mt19937_64& g, double rho, std::size_t n, double offset = 0.0) {
  std::normal_distribution<double> e;
  std::vector<double> x(n);
  double v = e(g);  // start in the stationary distribution: no transient
  for (auto& xi : x) {
    v = rho * v + std::sqrt(1.0 - rho * rho) * e(g);
    xi = offset + v;
  }
  return x;
}

double exact_var_of_mean(double rho, std::size_t n) {
  double s = 1.0, rk = 1.0;
  for (std::size_t k = 1; k < n; ++k) {
    rk *= rho;
    s += 2.0 * (1.0 - double(k) / double(n)) * rk;
  }
  return s / double(n);
}

struct Replicas {
  double se2_over_V = 0;  // <stderr^2> / V
  double coverage = 0;    // fraction with |mean| <= 1.96 stderr
  double n_eff = 0;       // <n_eff>
  double batch_se2_over_V = 0;
  int plateaus = 0;
};

Replicas replicate(double rho, std::size_t n, int reps, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  const double V = exact_var_of_mean(rho, n);
  Replicas r;
  for (int k = 0; k < reps; ++k) {
    const auto x = ar1(g, rho, n);
    const BlockingResult b = blocking(x);
    r.se2_over_V += b.stderr_ * b.stderr_ / V / reps;
    r.coverage += (std::fabs(b.mean) <= 1.96 * b.stderr_) / double(reps);
    r.n_eff += b.n_eff / reps;
    const BatchMeansResult bm = batch_means(x.data(), x.size(), 20);
    r.batch_se2_over_V += bm.stderr_ * bm.stderr_ / V / reps;
    r.plateaus += b.plateau;
  }
  return r;
}

}  // namespace

TEST_CASE("blocking gives the exact standard error of a correlated mean on average", "[steady_state]") {
  // 1000 replicas: the average of stderr^2 has a relative scatter of about
  // 1.5 %, so +-8 % is a five-sigma window around the exact V; the coverage
  // of the 95 % interval has a binomial scatter of 0.7 %.
  for (double rho : {0.0, 0.5, 0.9}) {
    INFO("rho = " << rho);
    const Replicas r = replicate(rho, 4096, 1000, 11);
    CHECK(r.plateaus == 1000);
    CHECK(r.se2_over_V == Approx(1.0).margin(0.08));
    CHECK(r.coverage >= 0.925);
    CHECK(r.coverage <= 0.97);
    // n_eff = var(x) / stderr^2 estimates 1/V = n (1-rho)/(1+rho) at large n.
    const double n_eff_exact = 1.0 / exact_var_of_mean(rho, 4096);
    CHECK(r.n_eff == Approx(n_eff_exact).epsilon(0.12));
  }
}

TEST_CASE("blocking is not optimistic on short strongly correlated series", "[steady_state]") {
  // n = 1000 at rho = 0.9 is only ~50 independent samples: the bias
  // correction must still keep <stderr^2> at V (uncorrected, the first
  // decorrelated level gives about 0.6 V).
  const Replicas r = replicate(0.9, 1000, 1000, 12);
  CHECK(r.se2_over_V == Approx(1.0).margin(0.1));
}

TEST_CASE("blocking flags a series much shorter than its correlation time", "[steady_state]") {
  // rho = 0.999: correlation time ~1000 samples, longer than the series of
  // 256, which holds well under one independent sample. It can pass for 20
  // or more independent samples (the runner's minimum) only when it happens
  // to look flat: in at most 5 % of replicas.
  std::mt19937_64 g(13);
  int fooled = 0;
  for (int k = 0; k < 200; ++k) {
    const BlockingResult b = blocking(ar1(g, 0.999, 256));
    fooled += b.plateau && b.n_eff >= 20;
  }
  CHECK(fooled <= 10);
}

TEST_CASE("batch means cross-check blocking", "[steady_state]") {
  // 20 batches of ~205 samples at rho = 0.9 are long compared with the
  // correlation time (~19 samples), so batch means are nearly unbiased
  // (low by ~5 %, the 1/b term).
  const Replicas r = replicate(0.9, 4096, 1000, 14);
  CHECK(r.batch_se2_over_V == Approx(0.95).margin(0.08));
  CHECK(r.batch_se2_over_V == Approx(r.se2_over_V).epsilon(0.15));
}

TEST_CASE("a constant series has zero error and its exact mean", "[steady_state]") {
  const std::vector<double> x(100, 0.25);
  const BlockingResult b = blocking(x);
  CHECK(b.mean == 0.25);
  CHECK(b.stderr_ == 0.0);
}

TEST_CASE("the delta method gives the scatter of a ratio of correlated means", "[steady_state]") {
  // a = 2 + u, b = 1 + 0.3 u + 0.3 w with u, w independent AR(1) (rho 0.8):
  // a and b are correlated with each other and in time. Over 600 replicas the
  // scatter of mean(a)/mean(b) must equal the typical reported stderr.
  std::mt19937_64 g(15);
  const int reps = 600;
  double sum = 0, sum2 = 0, se2 = 0;
  for (int k = 0; k < reps; ++k) {
    const auto u = ar1(g, 0.8, 2048), w = ar1(g, 0.8, 2048);
    std::vector<double> a(u.size()), b(u.size());
    for (std::size_t i = 0; i < u.size(); ++i) {
      a[i] = 2.0 + u[i];
      b[i] = 1.0 + 0.3 * u[i] + 0.3 * w[i];
    }
    const rheo::Estimate e = estimate_ratio(a.data(), b.data(), a.size());
    sum += e.mean;
    sum2 += e.mean * e.mean;
    se2 += e.stderr_ * e.stderr_;
  }
  const double mean = sum / reps, var = sum2 / reps - mean * mean;
  CHECK(mean == Approx(2.0).epsilon(0.01));
  // The scatter of a variance from 600 replicas is ~6 %.
  CHECK(se2 / reps == Approx(var).epsilon(0.2));
}

TEST_CASE("square root of a mean by the delta method", "[steady_state]") {
  // sqrt(mean x) with x = 4 + AR(1): stderr = stderr(mean x) / (2 sqrt(4)).
  std::mt19937_64 g(16);
  const auto x = ar1(g, 0.5, 4096, 4.0);
  const rheo::Estimate direct = estimate_mean(x.data(), x.size());
  const rheo::Estimate root = estimate_ratio(x.data(), nullptr, x.size(), 0.5);
  CHECK(root.mean == Approx(std::sqrt(direct.mean)).epsilon(1e-14));
  CHECK(root.stderr_ == Approx(direct.stderr_ / (2.0 * std::sqrt(direct.mean))).epsilon(1e-9));
}

TEST_CASE("MSER-5 finds the end of a step transient", "[steady_state]") {
  // 300 samples offset by +5 (five noise sd), then stationary AR(1) noise:
  // the truncation never leaves a biased sample in (start >= 300), and
  // throws away at most 100 of the 3700 stationary samples (MSER cuts a
  // little late when the noise right after the step happens to be large).
  std::mt19937_64 g(17);
  for (int k = 0; k < 20; ++k) {
    auto x = ar1(g, 0.5, 4000);
    for (int i = 0; i < 300; ++i) x[i] += 5.0;
    const MserResult m = mser_truncation(x.data(), x.size(), 0);
    CHECK(m.start >= 300);
    CHECK(m.start <= 400);
    CHECK_FALSE(m.at_limit);
  }
}

TEST_CASE("MSER-5 cuts a ramp transient where its leftover bias is below the noise", "[steady_state]") {
  // Offset 3 (1 - t/400) for t < 400. MSER trades bias for variance: after
  // truncation at d the mean still carries the bias 3 (400-d)^2 / (800 (n-d)),
  // which must be below 1.5 standard errors of the truncated mean, and no
  // more than 100 samples past the ramp's end may be thrown away.
  std::mt19937_64 g(18);
  const std::size_t n = 4000;
  for (int k = 0; k < 20; ++k) {
    auto x = ar1(g, 0.5, n);
    for (int i = 0; i < 400; ++i) x[i] += 3.0 * (1.0 - i / 400.0);
    const MserResult m = mser_truncation(x.data(), n, 0);
    const double d = double(m.start);
    const double bias = d < 400 ? 3.0 * (400 - d) * (400 - d) / (800.0 * (n - d)) : 0.0;
    const double se = std::sqrt(exact_var_of_mean(0.5, n - m.start));
    CHECK(bias < 1.5 * se);
    CHECK(m.start <= 500);
  }
}

TEST_CASE("MSER honours the minimum transient", "[steady_state]") {
  std::mt19937_64 g(19);
  auto x = ar1(g, 0.5, 4000);
  for (int i = 0; i < 300; ++i) x[i] += 5.0;
  // The minimum is past the real transient: never cut earlier than asked.
  CHECK(mser_truncation(x.data(), x.size(), 1000).start >= 1000);
  // The minimum is before it: the step is still found (plain MSER, batch 1).
  const MserResult m = mser_truncation(x.data(), x.size(), 100, 1);
  CHECK(m.start >= 300);
  CHECK(m.start <= 310);
  // A transient that has not ended within the first half of the data hits
  // the limit of the search window.
  auto y = ar1(g, 0.5, 1000);
  for (int i = 0; i < 900; ++i) y[i] += 10.0 * (1.0 - i / 900.0);
  CHECK(mser_truncation(y.data(), y.size(), 0).at_limit);
}

TEST_CASE("the chi-square quantile is the tabulated one", "[steady_state]") {
  // chi2.ppf(0.99, k): 6.635 (k=1), 9.210 (2), 15.086 (5), 23.209 (10), 37.566 (20).
  CHECK(chi2_quantile_99(1) == Approx(6.635).epsilon(0.01));
  CHECK(chi2_quantile_99(2) == Approx(9.210).epsilon(0.01));
  CHECK(chi2_quantile_99(5) == Approx(15.086).epsilon(0.005));
  CHECK(chi2_quantile_99(10) == Approx(23.209).epsilon(0.005));
  CHECK(chi2_quantile_99(20) == Approx(37.566).epsilon(0.005));
}

TEST_CASE("batch means with a Student-t half-width cover the true mean as claimed at n_eff ~ 40", "[steady_state]") {
  // AR(1) with tau_int = (1 + rho) / (2 (1 - rho)) = 10 samples, n = 800:
  // n_eff = n / (2 tau) = 40, 10 batches of 80. Over 1000 replicas the
  // interval mean +- stderr must cover 0 in kErrorConfidence = 0.683 of them
  // (binomial sd 0.015: +-0.045 is three of it). (Only about half
  // of these series would let a run stop: tau, the largest running sum, is
  // above 10 half the time, and then 10 batches of 8 tau do not fit.)
  const double rho = 19.0 / 21.0;
  std::mt19937_64 g(29);
  int covered = 0;
  double n_eff = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const auto x = ar1(g, rho, 800);
    const TBatchMeansResult b = batch_means_t(x);
    covered += std::fabs(b.mean) <= b.stderr_;
    n_eff += b.n_eff / 1000.0;
  }
  CHECK(double(covered) / 1000.0 == Approx(kErrorConfidence).margin(0.045));
  CHECK(n_eff == Approx(40.0).epsilon(0.35));
}

TEST_CASE("the integrated autocorrelation time of AR(1) series is (1 + rho) / (2 (1 - rho))", "[steady_state]") {
  // 100 replicas of 8000 samples at rho = 0.8 (tau = 4.5): the largest
  // running sum over windows up to 100 (22 tau) lies above tau by the noise
  // it picks up (the sum's sd at W = 100 is about tau sqrt(4 W / n) = 1.0,
  // so +35 % is generous), and on average never below tau - 10 %.
  std::mt19937_64 g(31);
  double mean_tau = 0.0;
  for (int k = 0; k < 100; ++k) {
    const auto x = ar1(g, 0.8, 8000);
    mean_tau += integrated_autocorrelation_time(x.data(), x.size(), 100).tau / 100.0;
  }
  CHECK(mean_tau >= 0.9 * 4.5);
  CHECK(mean_tau <= 1.35 * 4.5);
}
