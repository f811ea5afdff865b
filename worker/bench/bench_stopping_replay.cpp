// The stopping rule replayed on real sampled series (docs/accuracy.md, "The
// stopping rule replayed on long runs"): how far from the truth a run
// stopped by its error target lies, against what it claims, on a signal as
// the engine gives it rather than an AR(1) one (bench_stopping_rule).
//
// Input: CSV series with strain and sigma columns (`rheosweep-worker
// series JOB CHECKPOINT --columns strain,sigma`), each with the strain its
// steady part starts at (the result's steady_state_strain). The steady part
// of each is cut into consecutive stretches. Each stretch is as long as the
// rule takes to stop when a run starts there: check points 10 % apart
// counted from the stretch's start, batch_means_t on the stretch, the target
// on its half-width. (The runner counts check points from the start of
// shear and seeks the end of the transient again at each; a stretch here is
// steady from its first sample.) Its mean is compared with the mean of the
// rest of its series, the truth's stand-in, whose error (the whole series'
// error times sqrt(N / (N - n))) is added in quadrature. Beside it, the
// stretch of the same length right after is compared the same way: a run of
// fixed length, which no choice ended. Because the stretches tile each
// series, their deviations sum to about zero by construction: the replay
// measures the error bars, not a pull on the mean.
//
// Also printed per series: the relative sd and skewness of one sample, the
// autocorrelation of sigma at lags of 0.1 - 2 strain units, and the blocking
// error of the mean (non-overlapping blocks of 0.5 - 8 strain units, at
// least 8 of them), which shows where the correlation has run out.
//
//   bench_stopping_replay --series a.csv b.csv --steady-from 1.01,3.55 --targets 0.05,0.1,0.2
//
// Variants of the rule: --min-batches, --batch-tau, --divisor (check points
// 1/divisor apart), --confirm F (the target must also hold, projected as
// 1/sqrt(samples), at every earlier check with at least F of the samples),
// --two-stage C (the runner's planned rule, run.stopping "planned", with
// factor C: at the first check with enough batches a stretch within its
// target stops, any other gets its end fixed at n C (error / target)^2 and
// nothing is looked at again), and with
// it --stages (at that end, further stages, each fixed the same way and at
// least 1/divisor longer, until the target is met).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/stopping_rule.h"
#include "worker/analysis/steady_state.h"
#include "worker/bench/bench_args.h"
#include "worker/io/series_csv.h"
#include "worker/run/stopping_criterion.h"

namespace {

using rheo::analysis::TBatchMeansResult;

struct Variant {
  rheo::stopping::BatchRule rule;
  std::size_t divisor = rheo::stopping::kCheckDivisor;
  double confirm = 0.0;    // 0: off
  double two_stage = 0.0;  // 0: off (the sequential rule)
  bool stages = false;     // --stages: after the fixed end, further stages until the target is met
};

struct Series {
  std::string name;
  std::vector<double> x;  // sigma over the steady part
  double spacing = 0.0;   // strain per sample
  double whole_err = 0.0;
};

// One stretch's mean against the mean of the rest of its series.
struct Comparison {
  int n = 0, covered = 0;
  double z2 = 0, rest2 = 0, deviation2 = 0, strain = 0, n_eff = 0, batches = 0;
  std::vector<double> claimed;  // relative half-widths
  void add(const TBatchMeansResult& b, double truth, double truth_err, double strain_len) {
    const double d = b.mean - truth;
    const double e = std::sqrt(b.stderr_ * b.stderr_ + truth_err * truth_err);
    ++n;
    covered += std::fabs(d) <= e;
    z2 += d * d / (e * e);
    claimed.push_back(b.stderr_ / std::fabs(truth));
    rest2 += truth_err * truth_err / (truth * truth);
    deviation2 += d * d / (truth * truth);
    strain += strain_len;
    n_eff += b.n_eff;
    batches += static_cast<double>(b.batches);
  }
};

std::size_t next_check(std::size_t n, std::size_t divisor) {
  return n + (divisor == 0 ? 1 : std::max<std::size_t>(1, n / divisor));
}

// Whether a run on x[start, start + n) stops at its check point n.
bool stops_at(const Series& s, std::size_t start, std::size_t n, double target, const Variant& v,
              TBatchMeansResult& b) {
  b = rheo::analysis::batch_means_t(s.x.data() + start, n, v.rule);
  if (!rheo::stopping::target_met(b, target)) return false;
  if (v.confirm <= 0.0) return true;
  for (std::size_t c = rheo::stopping::kFirstCheck; c < n; c = next_check(c, v.divisor)) {
    if (static_cast<double>(c) < v.confirm * static_cast<double>(n)) continue;
    const TBatchMeansResult e = rheo::analysis::batch_means_t(s.x.data() + start, c, v.rule);
    if (e.enough && e.stderr_ * std::sqrt(static_cast<double>(c) / static_cast<double>(n)) > target * std::fabs(b.mean))
      return false;
  }
  return true;
}

// The length of a run that starts at `start`, and its estimate; 0 when the
// series ends first (a stretch must leave a rest to compare with).
std::size_t run_length(const Series& s, std::size_t start, double target, const Variant& v, TBatchMeansResult& b) {
  const std::size_t size = s.x.size();
  for (std::size_t n = rheo::stopping::kFirstCheck; start + n <= size && n < size; n = next_check(n, v.divisor)) {
    if (v.two_stage > 0.0) {
      b = rheo::analysis::batch_means_t(s.x.data() + start, n, v.rule);
      if (!rheo::stopping::decidable(b)) continue;
      // The runner's planned rule (common/stopping_rule.h) with C =
      // --two-stage; with --stages, at each end another stage (at least
      // 1/divisor longer) until the target is met.
      std::size_t want = rheo::stopping::planned_first_look(b, n, target, size, v.two_stage);
      if (want == 0) return n;
      while (true) {
        if (start + want > size || want >= size) return 0;
        const std::size_t end = want;
        b = rheo::analysis::batch_means_t(s.x.data() + start, end, v.rule);
        if (!v.stages || rheo::stopping::target_met(b, target)) return end;
        want = std::max(rheo::stopping::planned_steady_samples(end, b.stderr_ / std::fabs(b.mean), target, size,
                                                               v.two_stage),
                        next_check(end, v.divisor));
      }
    }
    if (stops_at(s, start, n, target, v, b)) return n;
  }
  return 0;
}

void replay(const Series& s, double target, const Variant& v, Comparison& stopped, Comparison& fixed) {
  const std::size_t size = s.x.size();
  double total = 0;
  for (double x : s.x) total += x;
  auto rest_mean = [&](std::size_t from, std::size_t n) {
    double w = 0;
    for (std::size_t i = from; i < from + n; ++i) w += s.x[i];
    return (total - w) / static_cast<double>(size - n);
  };
  auto rest_err = [&](std::size_t n) {
    return s.whole_err * std::sqrt(static_cast<double>(size) / static_cast<double>(size - n));
  };
  for (std::size_t start = 0;;) {
    TBatchMeansResult b;
    const std::size_t n = run_length(s, start, target, v, b);
    if (n == 0) return;
    stopped.add(b, rest_mean(start, n), rest_err(n), static_cast<double>(n) * s.spacing);
    if (start + 2 * n <= size)
      fixed.add(rheo::analysis::batch_means_t(s.x.data() + start + n, n, v.rule), rest_mean(start + n, n), rest_err(n),
                static_cast<double>(n) * s.spacing);
    start += n;
  }
}

void describe(const Series& s, double from, double to, const TBatchMeansResult& whole) {
  const std::vector<double>& x = s.x;
  const double n = static_cast<double>(x.size());
  double m = 0;
  for (double v : x) m += v;
  m /= n;
  double m2 = 0, m3 = 0;
  for (double v : x) {
    m2 += (v - m) * (v - m);
    m3 += (v - m) * (v - m) * (v - m);
  }
  m2 /= n;
  m3 /= n;
  std::printf("%s: %zu steady samples (strain %.2f to %.2f), sigma %.5g +- %.2f %% (its own error), tau %.1f samples\n",
              s.name.c_str(), x.size(), from, to, whole.mean, 100 * whole.stderr_ / std::fabs(whole.mean), whole.tau);
  std::printf("  one sample: relative sd %.3f, skewness %.2f; autocorrelation at strain", std::sqrt(m2) / std::fabs(m),
              m3 / std::pow(m2, 1.5));
  for (double lag : {0.1, 0.2, 0.5, 1.0, 2.0}) {
    const auto l = static_cast<std::size_t>(std::lround(lag / s.spacing));
    if (l == 0 || l >= x.size() / 2) break;
    double c = 0;
    for (std::size_t i = 0; i + l < x.size(); ++i) c += (x[i] - m) * (x[i + l] - m);
    std::printf(" %.1f: %+.3f", lag, c / (static_cast<double>(x.size() - l) * m2));
  }
  std::printf("\n  blocking error of the mean, blocks of strain");
  for (double len : {0.5, 1.0, 2.0, 4.0, 8.0}) {
    const auto b = static_cast<std::size_t>(std::lround(len / s.spacing));
    const std::size_t k = b ? x.size() / b : 0;
    if (k < 8) break;
    std::vector<double> means(k, 0.0);
    for (std::size_t j = 0; j < k; ++j) {
      for (std::size_t i = 0; i < b; ++i) means[j] += x[j * b + i];
      means[j] /= static_cast<double>(b);
    }
    double mm = 0, vv = 0;
    for (double v : means) mm += v;
    mm /= static_cast<double>(k);
    for (double v : means) vv += (v - mm) * (v - mm);
    vv /= static_cast<double>(k - 1);
    std::printf(" %.1f: %.2f %%", len, 100 * std::sqrt(vv / static_cast<double>(k)) / std::fabs(mm));
  }
  std::printf("\n");
}

double rms(double sum2, int n) { return n ? 100 * std::sqrt(sum2 / n) : 0.0; }

// The median, in per cent (a few stretches with too few batches for a
// stable error would swamp an rms).
double median_pc(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return 100 * (v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]));
}

int run(const std::vector<std::string>& files, const std::vector<double>& steady_from,
        const std::vector<double>& targets, const Variant& v) {
  if (steady_from.size() != files.size()) {
    std::fprintf(stderr, "--steady-from: one strain per --series file (%zu files, %zu strains)\n", files.size(),
                 steady_from.size());
    return 2;
  }
  std::vector<Series> all;
  for (std::size_t k = 0; k < files.size(); ++k) {
    std::map<std::string, std::vector<double>> c;
    try {
      c = rheo::io::read_series_csv(files[k], {"strain", "sigma"});
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
    const std::vector<double>& strain = c["strain"];
    Series s;
    s.name = files[k];
    if (strain.size() >= 2) s.spacing = (strain.back() - strain.front()) / static_cast<double>(strain.size() - 1);
    // The first steady sample lies at steady_state_strain (to round-off).
    for (std::size_t i = 0; i < strain.size(); ++i)
      if (strain[i] >= steady_from[k] - 0.5 * s.spacing) s.x.push_back(c["sigma"][i]);
    if (s.x.size() < 4 * rheo::stopping::kFirstCheck) {
      std::fprintf(stderr, "%s: %zu samples from strain %g on (--steady-from), too few to replay (at least %zu)\n",
                   files[k].c_str(), s.x.size(), steady_from[k], 4 * rheo::stopping::kFirstCheck);
      return 2;
    }
    const TBatchMeansResult whole = rheo::analysis::batch_means_t(s.x, v.rule);
    s.whole_err = whole.stderr_;
    describe(s, steady_from[k], strain.back(), whole);
    all.push_back(std::move(s));
  }
  std::printf("rule: batches of %g tau, at least %zu, checks 1/%zu apart", v.rule.batch_tau, v.rule.min_batches,
              v.divisor);
  if (v.two_stage > 0) std::printf(", two-stage (C = %g%s)", v.two_stage, v.stages ? ", then stages until met" : "");
  if (v.confirm > 0) std::printf(", confirmed from %g of the samples", v.confirm);
  std::printf("\n");
  std::printf("each stretch against the mean of the rest of its series (error added); calibrated: coverage %.3f, "
              "<z^2> near 1\n",
              rheo::stopping::kErrorConfidence);
  std::printf("%7s | %9s %8s %7s %7s %9s %9s %9s %7s %8s | %5s %9s %9s %7s %8s\n", "target", "stretches", "<strain>",
              "<n_eff>", "<B>", "claimed", "deviation", "rest err", "<z^2>", "coverage", "fixed", "claimed",
              "deviation", "<z^2>", "coverage");
  std::printf("%7s | %9s %8s %7s %7s %9s %9s %9s %7s %8s | %5s %9s %9s %7s %8s\n", "", "", "", "", "", "(median)",
              "(rms)", "(rms)", "", "", "", "(median)", "(rms)", "", "");
  for (double t : targets) {
    Comparison s, f;
    for (const Series& one : all) replay(one, t, v, s, f);
    if (s.n == 0) {
      std::printf("%7.3f | no stretch stopped\n", t);
      continue;
    }
    std::printf("%7.3f | %9d %8.2f %7.1f %7.1f %8.2f%% %8.2f%% %8.2f%% %7.2f %8.3f | %5d %8.2f%% %8.2f%% %7.2f %8.3f\n", t,
                s.n, s.strain / s.n, s.n_eff / s.n, s.batches / s.n, median_pc(s.claimed), rms(s.deviation2, s.n),
                rms(s.rest2, s.n), s.z2 / s.n, double(s.covered) / s.n, f.n, median_pc(f.claimed),
                rms(f.deviation2, f.n), f.n ? f.z2 / f.n : 0.0, f.n ? double(f.covered) / f.n : 0.0);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"the error-targeted stopping rule replayed on real sampled series (CSV: strain, sigma)"};
  std::vector<std::string> files;
  std::string steady_from, targets = "0.05,0.1,0.2";
  Variant v;
  app.add_option("--series", files, "CSV series, `rheosweep-worker series ... --columns strain,sigma`")->required();
  app.add_option("--steady-from", steady_from,
                 "comma list, one per file: the strain its steady part starts at (the result's steady_state_strain)")
      ->required();
  app.add_option("--targets", targets, "relative error targets, comma list, each in (0, 1]");
  app.add_option("--min-batches", v.rule.min_batches, "the batch floor (default: the rule's)")
      ->check(CLI::Range(2, 1000));
  app.add_option("--batch-tau", v.rule.batch_tau, "batch length in tau (default: the rule's)")
      ->check(CLI::Range(1.0, 1000.0));
  app.add_option("--divisor", v.divisor, "check points 1/divisor apart (0: every sample; default: the rule's)")
      ->check(CLI::Range(0, 1000));
  auto* confirm = app.add_option("--confirm", v.confirm, "also hold from every check with this share of the samples")
                      ->check(CLI::Range(0.0, 0.99));
  app.add_option("--two-stage", v.two_stage, "the planned rule: the end fixed once, at n C (error / target)^2")
      ->check(CLI::Range(0.0, 100.0))
      ->excludes(confirm);
  auto* two = app.get_option("--two-stage");
  app.add_flag("--stages", v.stages, "with --two-stage: at the fixed end, further stages until the target is met")
      ->needs(two);
  CLI11_PARSE(app, argc, argv);
  std::vector<double> from, target_list;
  if (!rheo::bench::checked_list("--steady-from", steady_from, 0.0, 1e7, false, from) ||
      !rheo::bench::checked_list("--targets", targets, 1e-6, 1.0, false, target_list))
    return 2;
  return run(files, from, target_list, v);
}
