// The stopping rule's choices, measured (docs/accuracy.md "The stopping
// rule"): how often a run stopped by the rule has an error bar that covers the
// true mean, on series whose truth is known.
//
// Each replica is a stationary AR(1) series x_t = mu + s (rho x_{t-1} + ...)
// with mean mu = 1, relative sd `--sd` and integrated autocorrelation time
// `--tau` samples (rho = (2 tau - 1) / (2 tau + 1)), grown sample by sample;
// at every check point of the rule (common/stopping_rule.h) it computes
// batch_means_t and stops when the target is met. At the stop it records
// whether |mean - mu| <= stderr (a calibrated rule: kErrorConfidence of the
// replicas), z^2 = ((mean - mu) / stderr)^2, n_eff and the samples used.
// Variants: batch length in tau (--batch-tau), the batch floor
// (--min-batches), the check spacing (--divisor; 0 checks every sample),
// the batch variance's shortfall correction (--bias-correction), and a
// two-stage rule (--two-stage C: at the first check with enough batches
// the end is fixed at n max(1, C (error / target)^2); a replica whose end
// lies past --n-max is not counted, so `stopped` falls short of the
// replicas).
//
//   bench_stopping_rule --tau 10 --sd 0.25 --targets 0.02,0.05,0.1 --replicas 2000
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/stopping_rule.h"
#include "worker/analysis/steady_state.h"
#include "worker/bench/bench_args.h"
#include "worker/run/stopping_criterion.h"

namespace {

struct Outcome {
  int stopped = 0, covered = 0;
  double z2 = 0, n_eff = 0, samples = 0;
};

// two_stage > 0: the two-stage variant (bench_stopping_replay --two-stage):
// the runner's planned rule (common/stopping_rule.h) with C = two_stage: at
// the first check with enough batches a replica within its target stops,
// any other gets its end fixed at n C (error / target)^2 and stops there.
Outcome run(double target, double tau, double sd, const rheo::stopping::BatchRule& rule, std::size_t divisor,
            double two_stage, int replicas, std::size_t n_max, std::uint64_t seed) {
  const double rho = (2.0 * tau - 1.0) / (2.0 * tau + 1.0);
  std::mt19937_64 g(seed);
  std::normal_distribution<double> e;
  Outcome o;
  std::vector<double> x;
  auto record = [&](const rheo::analysis::TBatchMeansResult& b, std::size_t n) {
    ++o.stopped;
    const double d = b.mean - 1.0;
    o.covered += std::fabs(d) <= b.stderr_;
    o.z2 += d * d / (b.stderr_ * b.stderr_);
    o.n_eff += b.n_eff;
    o.samples += static_cast<double>(n);
  };
  for (int k = 0; k < replicas; ++k) {
    x.clear();
    double v = e(g);
    std::size_t fixed_end = 0;
    for (std::size_t n = 1; n <= n_max; ++n) {
      v = rho * v + std::sqrt(1.0 - rho * rho) * e(g);
      x.push_back(1.0 + sd * v);
      if (fixed_end > 0) {
        if (n < fixed_end) continue;
        record(rheo::analysis::batch_means_t(x, rule), n);
        break;
      }
      const bool check = divisor == 0 ? n >= rheo::stopping::kFirstCheck : rheo::stopping::is_check_point(n, divisor);
      if (!check) continue;
      const auto b = rheo::analysis::batch_means_t(x, rule);
      if (two_stage > 0.0) {
        // The runner's planned rule (common/stopping_rule.h), with C = two_stage.
        if (!rheo::stopping::decidable(b)) continue;
        fixed_end = rheo::stopping::planned_first_look(b, n, target, n_max + 1, two_stage);
        if (fixed_end == 0) {
          record(b, n);
          break;
        }
        continue;
      }
      if (!rheo::stopping::target_met(b, target)) continue;
      record(b, n);
      break;
    }
  }
  if (o.stopped > 0) {
    o.z2 /= o.stopped;
    o.n_eff /= o.stopped;
    o.samples /= o.stopped;
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coverage of error bars at the stop of the error-targeted stopping rule, on AR(1) series"};
  double tau = 10.0, sd = 0.25;
  std::string targets = "0.02,0.05,0.1", batch_tau = "4", min_batches = "10", divisors = "10";
  int replicas = 2000;
  std::size_t n_max = 1000000;
  std::uint64_t seed = 7;
  app.add_option("--tau", tau, "integrated autocorrelation time of the series, samples (> 0.5)")
      ->check(CLI::Range(0.5000001, 1e6));
  app.add_option("--sd", sd, "relative standard deviation of one sample (> 0)")->check(CLI::Range(1e-12, 1e6));
  app.add_option("--targets", targets, "relative error targets, comma list");
  app.add_option("--batch-tau", batch_tau, "batch lengths in units of tau, comma list");
  app.add_option("--min-batches", min_batches, "batch floors, comma list");
  app.add_option("--divisor", divisors, "check spacings (check points grow by 1/divisor; 0: every sample), comma list");
  app.add_option("--replicas", replicas, "replicas per variant")->check(CLI::Range(1, 100000000));
  app.add_option("--n-max", n_max, "samples at most per replica")->check(CLI::Range(16, 1000000000));
  app.add_option("--seed", seed, "random seed");
  std::string two_stage = "0";
  app.add_option("--two-stage", two_stage,
                 "two-stage variants, comma list: the end fixed once at the first check with enough batches, at "
                 "n max(1, C (error / target)^2); 0: the sequential rule");
  int correction = 1;
  app.add_option("--bias-correction", correction, "1: batch variance corrected for its shortfall (BatchRule), 0: plain")
      ->check(CLI::IsMember({0, 1}));
  CLI11_PARSE(app, argc, argv);

  std::vector<double> ts_list, bt_list, mb_list, dv_list, two_list;
  using rheo::bench::checked_list;
  if (!checked_list("--targets", targets, 1e-6, 1.0, false, ts_list) ||
      !checked_list("--batch-tau", batch_tau, 1.0, 1000.0, false, bt_list) ||
      !checked_list("--min-batches", min_batches, 2.0, 1000.0, true, mb_list) ||
      !checked_list("--divisor", divisors, 0.0, 1000.0, true, dv_list) ||
      !checked_list("--two-stage", two_stage, 0.0, 100.0, false, two_list))
    return 2;
  std::printf("tau %g samples, relative sd %g, %d replicas; calibrated coverage %.3f\n", tau, sd, replicas,
              rheo::stopping::kErrorConfidence);
  std::printf("%7s %9s %11s %7s %9s %8s %8s %7s %8s %10s\n", "target", "batch_tau", "min_batches", "divisor",
              "two_stage", "stopped", "coverage", "<z^2>", "<n_eff>", "<samples>");
  for (double t : ts_list)
    for (double bt : bt_list)
      for (double mb : mb_list)
        for (double dv : dv_list)
          for (double ts : two_list) {
            rheo::stopping::BatchRule rule;
            rule.batch_tau = bt;
            rule.min_batches = static_cast<std::size_t>(mb);
            rule.bias_correction = correction != 0;
            const Outcome o = run(t, tau, sd, rule, static_cast<std::size_t>(dv), ts, replicas, n_max, seed);
            std::printf("%7.3f %9g %11g %7g %9g %8d %8.3f %7.3f %8.1f %10.0f\n", t, bt, mb, dv, ts, o.stopped,
                        o.stopped ? double(o.covered) / o.stopped : 0.0, o.z2, o.n_eff, o.samples);
            std::fflush(stdout);
          }
  return 0;
}
