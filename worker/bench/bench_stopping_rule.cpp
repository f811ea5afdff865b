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
// (--min-batches), the check spacing (--divisor; 0 checks every sample).
//
//   bench_stopping_rule --tau 10 --sd 0.25 --targets 0.02,0.05,0.1 --replicas 2000
//
// With --series FILE..., the same rule is replayed on real sampled series
// instead (CSV with strain and sigma columns, `rheosweep-worker series`):
// the steady part of each (strain > --steady-from) is cut into consecutive
// stretches, each as long as the rule takes to stop on it when it starts
// there, and each stopped mean is compared with the mean of the rest of its
// series, which stands for the truth (docs/accuracy.md, "The stopping rule
// replayed on long runs"). Beside it, a stretch of the same length right
// after, ended by no choice (a fixed-length run), compared the same way.
//
//   bench_stopping_rule --series a.csv b.csv --targets 0.05,0.1,0.2
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "common/stopping_rule.h"
#include "worker/analysis/steady_state.h"
#include "worker/io/series_csv.h"
#include "worker/run/stopping_criterion.h"

namespace {

struct Outcome {
  int stopped = 0, covered = 0;
  double z2 = 0, n_eff = 0, samples = 0;
};

Outcome run(double target, double tau, double sd, const rheo::stopping::BatchRule& rule, std::size_t divisor,
            int replicas, std::size_t n_max, std::uint64_t seed) {
  const double rho = (2.0 * tau - 1.0) / (2.0 * tau + 1.0);
  std::mt19937_64 g(seed);
  std::normal_distribution<double> e;
  Outcome o;
  std::vector<double> x;
  for (int k = 0; k < replicas; ++k) {
    x.clear();
    double v = e(g);
    for (std::size_t n = 1; n <= n_max; ++n) {
      v = rho * v + std::sqrt(1.0 - rho * rho) * e(g);
      x.push_back(1.0 + sd * v);
      const bool check = divisor == 0 ? n >= rheo::stopping::kFirstCheck : rheo::stopping::is_check_point(n, divisor);
      if (!check) continue;
      const auto b = rheo::analysis::batch_means_t(x, rule);
      if (!rheo::stopping::target_met(b, target)) continue;
      ++o.stopped;
      const double d = b.mean - 1.0;
      o.covered += std::fabs(d) <= b.stderr_;
      o.z2 += d * d / (b.stderr_ * b.stderr_);
      o.n_eff += b.n_eff;
      o.samples += static_cast<double>(n);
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

// One stretch's mean against the mean of the rest of its series, whose own
// error (truth_err) is added in quadrature: z = d / sqrt(e^2 + truth_err^2).
struct Comparison {
  int n = 0, covered = 0;
  double z2 = 0, claimed2 = 0, truth2 = 0, deviation = 0, deviation2 = 0, strain = 0, n_eff = 0;
  void add(const rheo::analysis::TBatchMeansResult& b, double truth, double truth_err, double strain_len) {
    const double d = b.mean - truth;
    const double e = std::sqrt(b.stderr_ * b.stderr_ + truth_err * truth_err);
    ++n;
    covered += std::fabs(d) <= e;
    z2 += d * d / (e * e);
    claimed2 += b.stderr_ * b.stderr_ / (truth * truth);
    truth2 += truth_err * truth_err / (truth * truth);
    deviation += d / truth;
    deviation2 += d * d / (truth * truth);
    strain += strain_len;
    n_eff += b.n_eff;
  }
};

struct Replay {
  Comparison stopped, fixed;
};

// The rule replayed on the steady series x (sample spacing `spacing` in strain).
// whole_err: the error of the mean of all of x; the rest of the series, n
// samples fewer, is taken to have whole_err sqrt(N / (N - n)).
double g_confirm = 0.0;  // --confirm
double g_two_stage = 0.0;  // --two-stage

// Whether the target holds at the check point n of x[start, start + n) and,
// with --confirm F, also projected from every earlier check point n_j >= F n
// of the same stretch (e_j sqrt(n_j / n) <= target, where e_j had enough batches).
bool stop_here(const std::vector<double>& x, std::size_t start, std::size_t n, double target,
               const rheo::stopping::BatchRule& rule, std::size_t divisor, rheo::analysis::TBatchMeansResult& b) {
  b = rheo::analysis::batch_means_t(x.data() + start, n, rule);
  if (!rheo::stopping::target_met(b, target)) return false;
  if (g_confirm <= 0.0) return true;
  for (std::size_t c = rheo::stopping::kFirstCheck; c < n; c += divisor == 0 ? 1 : std::max<std::size_t>(1, c / divisor)) {
    if (static_cast<double>(c) < g_confirm * static_cast<double>(n)) continue;
    const auto e = rheo::analysis::batch_means_t(x.data() + start, c, rule);
    if (!e.enough) continue;
    if (e.stderr_ * std::sqrt(static_cast<double>(c) / static_cast<double>(n)) > target * std::fabs(b.mean)) return false;
  }
  return true;
}

void replay(const std::vector<double>& x, double whole_err, double spacing, double target,
            const rheo::stopping::BatchRule& rule, std::size_t divisor, Replay& out) {
  double total = 0;
  for (double v : x) total += v;
  auto truth_err = [&](std::size_t n) {
    return whole_err * std::sqrt(static_cast<double>(x.size()) / static_cast<double>(x.size() - n));
  };
  auto truth_without = [&](std::size_t from, std::size_t n) {
    double w = 0;
    for (std::size_t i = from; i < from + n; ++i) w += x[i];
    return (total - w) / static_cast<double>(x.size() - n);
  };
  std::size_t start = 0;
  while (true) {
    std::size_t n = rheo::stopping::kFirstCheck;
    bool stopped = false;
    rheo::analysis::TBatchMeansResult b;
    while (start + n < x.size()) {
      if (g_two_stage > 0.0) {
        b = rheo::analysis::batch_means_t(x.data() + start, n, rule);
        if (b.enough && b.mean != 0.0) {
          const double rel = b.stderr_ / std::fabs(b.mean);
          const auto end = static_cast<std::size_t>(
              std::ceil(static_cast<double>(n) * std::max(1.0, g_two_stage * rel * rel / (target * target))));
          if (start + end >= x.size()) break;
          n = end;
          b = rheo::analysis::batch_means_t(x.data() + start, n, rule);
          stopped = true;
          break;
        }
        n += divisor == 0 ? 1 : std::max<std::size_t>(1, n / divisor);
        continue;
      }
      if (stop_here(x, start, n, target, rule, divisor, b)) {
        stopped = true;
        break;
      }
      n += divisor == 0 ? 1 : std::max<std::size_t>(1, n / divisor);
    }
    if (!stopped) return;
    out.stopped.add(b, truth_without(start, n), truth_err(n), n * spacing);
    if (start + 2 * n < x.size())
      out.fixed.add(rheo::analysis::batch_means_t(x.data() + start + n, n, rule), truth_without(start + n, n),
                    truth_err(n), n * spacing);
    start += n;
  }
}

int replay_series(const std::vector<std::string>& files, const std::vector<double>& steady_from,
                  const std::vector<double>& targets,
                  const rheo::stopping::BatchRule& rule, std::size_t divisor) {
  if (steady_from.size() != 1 && steady_from.size() != files.size()) {
    std::fprintf(stderr, "--steady-from: give one strain, or one per --series file (%zu files, %zu strains)\n",
                 files.size(), steady_from.size());
    return 2;
  }
  std::vector<std::vector<double>> series;
  std::vector<double> spacing, whole_err;
  for (std::size_t file = 0; file < files.size(); ++file) {
    const std::string& f = files[file];
    const double from = steady_from.size() == 1 ? steady_from[0] : steady_from[file];
    std::map<std::string, std::vector<double>> c;
    try {
      c = rheo::io::read_series_csv(f, {"strain", "sigma"});
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
    const auto& strain = c["strain"];
    std::vector<double> x;
    for (std::size_t i = 0; i < strain.size(); ++i)
      if (strain[i] > from) x.push_back(c["sigma"][i]);
    if (x.size() < 2 * rheo::stopping::kFirstCheck || strain.size() < 2) {
      std::fprintf(stderr, "%s: %zu samples after strain %g, too few to replay\n", f.c_str(), x.size(), from);
      return 2;
    }
    const auto whole = rheo::analysis::batch_means_t(x, rule);
    whole_err.push_back(whole.stderr_);
    spacing.push_back((strain.back() - strain.front()) / static_cast<double>(strain.size() - 1));
    std::printf("%s: %zu steady samples (strain %.2f to %.2f), sigma %.5g +- %.2f %% (its own error), tau %.1f samples\n",
                f.c_str(), x.size(), from, strain.back(), whole.mean, 100 * whole.stderr_ / whole.mean, whole.tau);
    series.push_back(std::move(x));
  }
  std::printf("each stretch against the mean of the rest of its series; calibrated: coverage %.3f, <z^2> near 1\n",
              rheo::stopping::kErrorConfidence);
  std::printf("%7s | %5s %8s %8s %9s %9s %9s %7s %8s %16s | %5s %9s %9s %7s %8s\n", "target", "stops", "<strain>",
              "<n_eff>", "claimed", "deviation", "truth err", "<z^2>", "coverage", "mean deviation", "fixed", "claimed",
              "deviation", "<z^2>", "coverage");
  for (double t : targets) {
    Replay r;
    for (std::size_t k = 0; k < series.size(); ++k) replay(series[k], whole_err[k], spacing[k], t, rule, divisor, r);
    const Comparison& s = r.stopped;
    const Comparison& f = r.fixed;
    if (s.n == 0) {
      std::printf("%7.3f | no stretch stopped\n", t);
      continue;
    }
    const double mean_dev = s.deviation / s.n;
    const double sd_dev = std::sqrt(std::max(0.0, s.deviation2 / s.n - mean_dev * mean_dev));
    const double fn = f.n ? f.n : 1;
    std::printf("%7.3f | %5d %8.2f %8.1f %8.2f%% %8.2f%% %8.2f%% %7.2f %8.3f %+7.2f +- %4.2f%% | %5d %8.2f%% %8.2f%% %7.2f %8.3f\n",
                t, s.n, s.strain / s.n, s.n_eff / s.n, 100 * std::sqrt(s.claimed2 / s.n),
                100 * std::sqrt(s.deviation2 / s.n), 100 * std::sqrt(s.truth2 / s.n), s.z2 / s.n, double(s.covered) / s.n, 100 * mean_dev,
                100 * sd_dev / std::sqrt(double(s.n)), f.n, 100 * std::sqrt(f.claimed2 / fn),
                100 * std::sqrt(f.deviation2 / fn), f.z2 / fn, f.covered / fn);
  }
  return 0;
}

std::vector<double> numbers(const std::string& s) {
  std::vector<double> v;
  std::stringstream in(s);
  for (std::string t; std::getline(in, t, ',');) v.push_back(std::stod(t));
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coverage of error bars at the stop of the error-targeted stopping rule, on AR(1) series or on real ones"};
  double tau = 10.0, sd = 0.25;
  std::string targets = "0.02,0.05,0.1", batch_tau = "4", min_batches = "10", divisors = "10";
  int replicas = 2000;
  std::size_t n_max = 1000000;
  std::uint64_t seed = 7;
  app.add_option("--tau", tau, "integrated autocorrelation time of the series, samples");
  app.add_option("--sd", sd, "relative standard deviation of one sample");
  app.add_option("--targets", targets, "relative error targets, comma list");
  app.add_option("--batch-tau", batch_tau, "batch lengths in units of tau, comma list");
  app.add_option("--min-batches", min_batches, "batch floors, comma list");
  app.add_option("--divisor", divisors, "check spacings (check points grow by 1/divisor; 0: every sample), comma list");
  app.add_option("--replicas", replicas, "replicas per variant");
  app.add_option("--n-max", n_max, "samples at most per replica");
  app.add_option("--seed", seed, "random seed");
  int correction = 1;
  app.add_option("--bias-correction", correction, "1: batch variance corrected for its shortfall (BatchRule), 0: plain");
  std::vector<std::string> series;
  std::string steady_from = "1";
  app.add_option("--confirm", g_confirm,
                 "with --series: the target must also hold, projected as 1/sqrt(samples), at every earlier check "
                 "point with at least this fraction of the samples (0: off)");
  app.add_option("--two-stage", g_two_stage,
                 "with --series: a two-stage rule instead; at the first check with enough batches, the end is fixed "
                 "at n max(1, C (error / target)^2) and the run stops there without looking again (C: this factor)");
  app.add_option("--series", series, "replay on these CSV series (strain and sigma columns) instead of AR(1) ones");
  app.add_option("--steady-from", steady_from,
                 "with --series: the steady part starts after this strain (one for all, or a comma list, one per file: "
                 "the result's steady_state_strain)");
  CLI11_PARSE(app, argc, argv);

  if (!series.empty()) {
    // The rule every result uses, unless a variant is asked for (first value of each list).
    rheo::stopping::BatchRule rule;
    if (app.count("--batch-tau")) rule.batch_tau = numbers(batch_tau).at(0);
    if (app.count("--min-batches")) rule.min_batches = static_cast<std::size_t>(numbers(min_batches).at(0));
    rule.bias_correction = correction != 0;
    const std::size_t divisor =
        app.count("--divisor") ? static_cast<std::size_t>(numbers(divisors).at(0)) : rheo::stopping::kCheckDivisor;
    std::printf("rule: batches of %g tau, at least %zu, checks every 1/%zu more samples\n", rule.batch_tau,
                rule.min_batches, divisor);
    return replay_series(series, numbers(steady_from), numbers(targets), rule, divisor);
  }

  std::printf("tau %g samples, relative sd %g, %d replicas; calibrated coverage %.3f\n", tau, sd, replicas,
              rheo::stopping::kErrorConfidence);
  std::printf("%7s %9s %11s %7s %8s %8s %7s %8s %10s\n", "target", "batch_tau", "min_batches", "divisor", "stopped",
              "coverage", "<z^2>", "<n_eff>", "<samples>");
  for (double t : numbers(targets))
    for (double bt : numbers(batch_tau))
      for (double mb : numbers(min_batches))
        for (double dv : numbers(divisors)) {
          rheo::stopping::BatchRule rule;
          rule.batch_tau = bt;
          rule.min_batches = static_cast<std::size_t>(mb);
          rule.bias_correction = correction != 0;
          const Outcome o = run(t, tau, sd, rule, static_cast<std::size_t>(dv), replicas, n_max, seed);
          std::printf("%7.3f %9g %11g %7g %8d %8.3f %7.3f %8.1f %10.0f\n", t, bt, mb, dv, o.stopped,
                      o.stopped ? double(o.covered) / o.stopped : 0.0, o.z2, o.n_eff, o.samples);
          std::fflush(stdout);
        }
  return 0;
}
