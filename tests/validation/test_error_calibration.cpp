// Error-targeted stopping is calibrated: with a target on the relative
// stderr of sigma, the runner stops when its estimate says so; over
// independent seeds the actual error of the mean must then be as small as
// claimed, not smaller only on paper. Targets of 2 %, 5 % and 10 %: at 5 %
// and 10 % the runs stop at n_eff of 25-120 (median 44; docs/accuracy.md),
// where blocking was optimistic, and the batch means with Student-t
// half-widths (worker/analysis/steady_state.h, common/stopping_rule.h)
// must still be right. The planned rule (run.stopping "planned") at 2 %,
// where the target binds: each run's own error at its planned end is
// checked the same way (it may end above the target, and says so).
//
// The truth is unknown, so each seed is compared with the mean of the others
// (leave-one-out): d_s = m_s - mean_{k != s} m_k, whose variance, if the
// reported stderrs e_k are right, is e_s^2 + sum_{k != s} e_k^2 / (K-1)^2.
// Every result states the coverage of mean +- stderr (stderr_confidence,
// 0.6827: that of +-1 sd of a Gaussian, so the reported stderr stands for
// one sd). Two checks:
//  - Share: |d_s| / sigma <= target in at least the share a calibrated
//    estimator gives. A run stopped at e_s <= target has P(|m_s - truth| <=
//    target) >= the confidence; the leave-one-out comparison adds the
//    others' error, so the expected share is P(|Z| <= z_c target / sd(d_s)),
//    z_c the Gaussian quantile of the confidence (1 for 0.6827), per seed.
//    The observed count must be above the 1st percentile of that binomial.
//  - Scale: z_s = d_s / sd(d_s); a calibrated estimator gives mean z^2 near 1
//    (a Student-t half-width from B batches gives (B-1)/(B-3) / t_q^2, 1.05
//    to 1.15 for B = 10-32), an optimistic one more. sum z_s^2 must be below
//    the 99 % quantile of chi^2 with K degrees of freedom (the z_s are weakly
//    correlated through the shared mean, which only lowers sum z^2).
// N = 100 at phi 0.80, rate 1e-2, so that each seed takes about a second at
// most (docs/accuracy.md, "Calibration").
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>
#include <vector>

#include "worker/analysis/steady_state.h"
#include "worker/run/job_runner.h"

namespace {

// P(X <= k) for X ~ Binomial(n, p), by summing the terms (prob_k varies per
// seed, so the count is a Poisson-binomial; the smallest p is a bound).
double binomial_cdf(int k, int n, double p) {
  double c = 0.0;
  for (int i = 0; i <= k; ++i) c += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) +
                                             i * std::log(p) + (n - i) * std::log1p(-p));
  return c;
}

// The z with P(|Z| <= z) = confidence for a standard Gaussian (bisection).
double gaussian_half_width(double confidence) {
  double lo = 0.0, hi = 10.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erf(mid / std::sqrt(2.0)) < confidence ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

void check_calibration(double target, int seeds, std::uint64_t first_seed,
                       rheo::RunParams::Stopping stopping = rheo::RunParams::Stopping::sequential) {
  const bool planned = stopping == rheo::RunParams::Stopping::planned;
  int at_plan = 0;
  std::vector<double> m, e;
  double confidence = 0.0;
  for (int s = 1; s <= seeds; ++s) {
    rheo::JobSpec job;
    job.phi = 0.80;
    job.rate = 1e-2;
    job.n = 100;
    job.seed = first_seed + s;
    job.run.rel_error = target;
    job.run.strain_max = 400.0;
    job.observables = {"flow"};
    job.run.stopping = stopping;
    const rheo::Result r = rheo::run_job(job);
    INFO("seed " << job.seed << ": " << rheo::to_string(r.status) << " " << r.reason);
    const rheo::Estimate sig = r.observables.at("sigma");
    if (planned && r.status == rheo::Status::planned_length) {
      // The planned end: the error is what it came to, and the result says
      // whether it is within the target.
      ++at_plan;
      CHECK(r.target_met == (sig.stderr_ <= target * sig.mean));
    } else {
      REQUIRE(r.status == rheo::Status::converged);
      REQUIRE(r.target_met);
      CHECK(sig.stderr_ <= target * sig.mean * (1 + 1e-12));
    }
    REQUIRE(r.stderr_confidence == rheo::analysis::kErrorConfidence);
    confidence = r.stderr_confidence;
    m.push_back(sig.mean);
    e.push_back(sig.stderr_);
    std::cout << "seed " << job.seed << ": strain " << r.strain << " (steady from " << r.steady_state_strain
              << "), sigma " << sig.mean << " +- " << sig.stderr_ << " (n_eff " << sig.n_eff << ", "
              << r.notes.at("sigma_batches") << ")\n";
  }
  const double zc = gaussian_half_width(confidence);
  double sum = 0, sum_e2 = 0;
  for (int s = 0; s < seeds; ++s) {
    sum += m[s];
    sum_e2 += e[s] * e[s];
  }
  const double grand = sum / seeds;
  int within = 0;
  double chi2 = 0, p_min = 1.0, p_sum = 0.0;
  for (int s = 0; s < seeds; ++s) {
    const double others = (sum - m[s]) / (seeds - 1);
    const double d = m[s] - others;
    const double sd = std::sqrt(e[s] * e[s] + (sum_e2 - e[s] * e[s]) / ((seeds - 1.0) * (seeds - 1.0)));
    const double p = std::erf(zc * target * grand / sd / std::sqrt(2.0));  // P(|d| <= target sigma) if calibrated
    p_min = std::min(p_min, p);
    p_sum += p;
    if (std::fabs(d) <= target * grand) ++within;
    chi2 += (d / sd) * (d / sd);
  }
  // Smallest count that is not below the 1st percentile of Binomial(K, p_min).
  int k_min = 0;
  while (binomial_cdf(k_min, seeds, p_min) < 0.01) ++k_min;
  const double spread = [&] {
    double v = 0;
    for (double x : m) v += (x - grand) * (x - grand);
    return std::sqrt(v / (seeds - 1));
  }();
  std::cout << "target " << target * 100 << " %, K = " << seeds << ": mean sigma " << grand
            << ", spread of means (sd) " << spread / grand * 100 << " %, rms reported stderr "
            << std::sqrt(sum_e2 / seeds) / grand * 100 << " % (confidence " << confidence << ")\n"
            << "within target: " << within << " of " << seeds << " (expected " << p_sum << ", at least " << k_min
            << " required); sum z^2 = " << chi2 << " (99 % quantile " << rheo::analysis::chi2_quantile_99(seeds)
            << ")\n";
  CHECK(within >= k_min);
  CHECK(chi2 <= rheo::analysis::chi2_quantile_99(seeds));
  // Where the target binds, the planned rule must have planned: most runs
  // end at their planned length, not at the first estimate.
  if (planned) {
    std::cout << "planned: " << at_plan << " of " << seeds << " at their planned length\n";
    CHECK(at_plan >= seeds / 2);
  }
}

}  // namespace

TEST_CASE("a 2 % error target gives means that are within 2 % as often as claimed", "[validation]") {
  check_calibration(0.02, 16, 1000);
}

TEST_CASE("a 5 % error target, met at n_eff 30-80, gives means within 5 % as often as claimed", "[validation]") {
  check_calibration(0.05, 32, 2000);
}

TEST_CASE("a 10 % error target, met at the batch floor, gives means within 10 % as often as claimed", "[validation]") {
  check_calibration(0.10, 32, 3000);
}

// The planned rule (run.stopping "planned") where the target binds: at 2 %
// the first estimate with enough batches is well above the target, so the
// end is fixed from it, and the error bars at that end must hold as well.
TEST_CASE("the planned rule at a 2 % target gives means within their errors as often as claimed", "[validation]") {
  check_calibration(0.02, 24, 4000, rheo::RunParams::Stopping::planned);
}
