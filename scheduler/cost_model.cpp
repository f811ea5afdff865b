#include "scheduler/cost_model.h"

#include <algorithm>
#include <cmath>

#include "common/stopping_rule.h"
#include "common/student_t.h"

namespace rheo::cost {

namespace {

// Kernel widths: observations this far from the job in phi, decades of rate
// and doublings of N weigh exp(-1/2) of one at the same point.
constexpr double kPhiWidth = 0.01;
constexpr double kRateWidth = 0.5;
constexpr double kNWidth = 1.0;
// ...and in mu / (1 + mu) (0 frictionless, 1/2 at mu = 1): mu 0.1 against 0
// weighs 0.66, mu 1 against 0.3 0.027 and against 0 4e-6.
constexpr double kFrictionWidth = 0.1;
// The prior's (or the global correction's) weight against the kernel sum:
// one observation at the job's own point outweighs it two to one.
constexpr double kPriorWeight = 0.5;
// The global correction of K, c and T is the mean log-ratio shrunk by this
// many pseudo observations of zero.
constexpr double kGlobalShrink = 1.0;

double lrate(double rate) { return std::log10(rate > 0.0 ? rate : 1.0); }
double ln2(int n) { return std::log2(static_cast<double>(std::max(n, 1))); }
double friction_coordinate(double mu) { return mu > 0.0 ? mu / (1.0 + mu) : 0.0; }

bool usable(const Observation& o) {
  return o.n > 0 && o.strain > o.steady_strain && o.rel_error > 0.0 && o.n_eff > 0.0 &&
         std::isfinite(o.rel_error) && std::isfinite(o.n_eff);
}

}  // namespace

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

Model::Learned Model::learn(std::vector<Point> at, std::vector<double> log_ratio, double shrink) {
  Learned l;
  double sum = 0.0;
  for (double r : log_ratio) sum += r;
  l.global = log_ratio.empty() ? 0.0 : sum / (static_cast<double>(log_ratio.size()) + shrink);
  l.at = std::move(at);
  l.log_ratio = std::move(log_ratio);
  return l;
}

double Model::correction(const Learned& l, double phi, double rate, int n, double mu) const {
  double w_sum = kPriorWeight, r_sum = kPriorWeight * l.global;
  const double lr = lrate(rate), lnn = ln2(n), fm = friction_coordinate(mu);
  for (std::size_t k = 0; k < l.at.size(); ++k) {
    const double a = (phi - l.at[k].phi) / kPhiWidth, b = (lr - l.at[k].lrate) / kRateWidth,
                 c = (lnn - l.at[k].ln) / kNWidth, d = (fm - l.at[k].friction) / kFrictionWidth;
    const double w = std::exp(-0.5 * (a * a + b * b + c * c + d * d));
    w_sum += w;
    r_sum += w * l.log_ratio[k];
  }
  return std::exp(r_sum / w_sum);
}

double Model::prior_error_strain(double phi, double rate, int n) const {
  const double r = rate > 0.0 ? rate : 1e-3;
  const double phi_term = std::clamp(std::pow(prior_.phi_factor, (0.80 - phi) / 0.02), 1.0 / 3.0, 9.0);
  return prior_.k_ref * std::pow(r / 1e-3, -prior_.rate_exponent) *
         std::pow(static_cast<double>(std::max(n, 1)) / 1000.0, -prior_.n_exponent) * phi_term;
}

Model::Model(std::vector<Observation> observations, Prior prior) : prior_(prior) {
  for (auto& o : observations)
    if (usable(o)) obs_.push_back(std::move(o));
  std::vector<Point> at;
  std::vector<double> rk, rc, rt;
  std::vector<double> overhead;
  // Loop-time fit T = u ps + v m (m = samples x q(N)), weights 1 / T^2.
  double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
  for (const Observation& o : obs_) {
    const Point p{o.phi, lrate(o.rate), ln2(o.n), friction_coordinate(o.mu)};
    const double measured = o.strain - o.steady_strain;
    at.push_back(p);
    rk.push_back(std::log(measured * o.rel_error * o.rel_error / prior_error_strain(o.phi, o.rate, o.n)));
    rc.push_back(std::log(measured / o.n_eff / prior_.correlation_strain));
    // The cut past the minimum transient; a cut at the minimum (0) counts as
    // a tenth of the prior's, so the log stays finite.
    const double extra = std::max(o.steady_strain - o.transient_min, 0.1 * prior_.transient_extra);
    rt.push_back(std::log(extra / prior_.transient_extra));
    if (o.particle_steps_per_s > 0.0 && o.steps > 0.0) {
      const double ps = o.steps * o.n, loop = ps / o.particle_steps_per_s;
      const double m = o.strain / o.sample_strain * sample_cost(o.n);
      const double w = 1.0 / (loop * loop);
      a11 += w * ps * ps;
      a12 += w * ps * m;
      a22 += w * m * m;
      b1 += w * ps * loop;
      b2 += w * m * loop;
      overhead.push_back(std::max(0.0, o.wall_s - loop));
      ++n_speed_;
    }
  }
  k_ = learn(at, std::move(rk), kGlobalShrink);
  c_ = learn(at, std::move(rc), kGlobalShrink);
  t_ = learn(std::move(at), std::move(rt), kGlobalShrink);
  u_ = v_ = 1.0 / prior_.particle_steps_per_s;
  if (n_speed_ > 0) {
    const double det = a11 * a22 - a12 * a12;
    bool fitted = false;
    if (n_speed_ >= 2 && det > 1e-6 * a11 * a22) {
      const double u = (b1 * a22 - b2 * a12) / det, v = (a11 * b2 - a12 * b1) / det;
      if (u > 0.0 && v >= 0.0) {
        u_ = u;
        v_ = v;
        fitted = true;
      }
    }
    if (!fitted) {
      // One parameter: v = u, T = u (ps + m).
      const double den = a11 + 2 * a12 + a22;
      if (den > 0.0 && b1 + b2 > 0.0) u_ = v_ = (b1 + b2) / den;
    }
  }
  overhead_s_ = overhead.empty() ? prior_.overhead_s : median(std::move(overhead));
}

double Model::error_strain(double phi, double rate, int n, double mu) const {
  return prior_error_strain(phi, rate, n) * correction(k_, phi, rate, n, mu);
}

double Model::correlation_strain(double phi, double rate, int n, double mu) const {
  return prior_.correlation_strain * correction(c_, phi, rate, n, mu);
}

double Model::transient_extra(double phi, double rate, int n, double mu) const {
  return prior_.transient_extra * correction(t_, phi, rate, n, mu);
}

double Model::sample_cost(int n) const {
  return prior_.sample_cost_base + prior_.sample_cost_per_particle * static_cast<double>(n);
}

double Model::run_seconds(const JobSpec& job, double steps) const {
  const double gdot = job.rate > 0.0 ? job.rate : 1.0;
  const double samples = job.observables.empty() ? 0.0 : steps * gdot * job.numerics.dt / job.run.sample_strain;
  return u_ * steps * job.n + v_ * samples * sample_cost(job.n);
}

double Model::overhead_s() const { return overhead_s_; }

Prediction Model::finish(const JobSpec& job, Prediction p) const {
  const double gdot = job.rate > 0.0 ? job.rate : 1.0;  // strains are times at rate 0 (docs/job.md)
  const double total = p.transient_strain + p.measure_strain;
  if (job.observables.empty()) {
    p.strain = job.run.strain_max;
    p.ends_by = "integrate_only";
  } else if (total >= job.run.strain_max) {
    p.strain = job.run.strain_max;
    p.ends_by = "strain_max";
  } else {
    p.strain = total;
  }
  p.steps = std::ceil(p.strain / (gdot * job.numerics.dt));
  if (job.run.steps_max > 0 && p.steps >= static_cast<double>(job.run.steps_max)) {
    p.steps = static_cast<double>(job.run.steps_max);
    p.strain = p.steps * gdot * job.numerics.dt;
    p.ends_by = "steps_max";
  }
  if (job.run.particle_steps_max > 0) {
    const double cap = std::max(1.0, std::floor(static_cast<double>(job.run.particle_steps_max) / job.n));
    if (p.steps >= cap) {
      p.steps = cap;
      p.strain = p.steps * gdot * job.numerics.dt;
      p.ends_by = "particle_steps_max";
    }
  }
  p.particle_steps = p.steps * job.n;
  p.seconds = run_seconds(job, p.steps) + overhead_s();
  return p;
}

Prediction Model::predict(const JobSpec& job) const { return predict_running(job, 0.0, -1.0); }

Prediction Model::predict_running(const JobSpec& job, double strain_done, double rel_error) const {
  Prediction p;
  const double mu = job.model.mu;
  p.error_strain = error_strain(job.phi, job.rate, job.n, mu);
  p.correlation_strain = correlation_strain(job.phi, job.rate, job.n, mu);
  p.transient_strain = job.run.strain_transient_min + transient_extra(job.phi, job.rate, job.n, mu);
  const double measured = strain_done - p.transient_strain;
  if (rel_error > 0.0 && measured > 0.0) {
    // The job's own error so far is an observation of K worth about
    // measured / c independent samples; the model's counts as 10.
    const double w = measured / p.correlation_strain / 10.0;
    const double own = measured * rel_error * rel_error;
    p.error_strain = std::exp((w * std::log(own) + std::log(p.error_strain)) / (w + 1.0));
  }
  // The rule (common/stopping_rule.h): batches of batch_tau tau_int =
  // batch_tau c / 2 of strain, at least min_batches of them (the floor), and
  // a Student-t half-width, t_{B-1}(q) times the plain stderr, with B the
  // batches that fit (at most max_batches). The rule is looked at every
  // 1 / kCheckDivisor growth of the series: it overshoots by half of that on
  // average.
  const stopping::BatchRule rule;
  const double batch_strain = std::max(rule.batch_tau * 0.5 * p.correlation_strain, job.run.sample_strain);
  const double plain = p.error_strain / (job.run.rel_error * job.run.rel_error);
  const double fit = std::floor(plain / batch_strain);
  const double batches = std::clamp(fit, static_cast<double>(rule.min_batches), static_cast<double>(rule.max_batches));
  const double q = student_t_quantile(0.5 * (1.0 + stopping::kErrorConfidence), batches - 1.0);
  const double target = plain * q * q;
  const double floor = static_cast<double>(rule.min_batches) * batch_strain;
  const double overshoot = 1.0 + 0.5 / static_cast<double>(stopping::kCheckDivisor);
  p.measure_strain = std::max(target, floor) * overshoot;
  p.ends_by = target >= floor ? "target" : "floor";
  return finish(job, p);
}

}  // namespace rheo::cost
