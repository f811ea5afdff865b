#include "worker/run/series_estimates.h"

#include <cmath>
#include <stdexcept>

#include "worker/analysis/steady_state.h"

namespace rheo {

namespace {

bool usable(const Estimate& e) { return std::isfinite(e.mean) && std::isfinite(e.stderr_) && std::isfinite(e.n_eff); }

Estimate scaled(Estimate e, double c) {
  e.mean *= c;
  e.stderr_ *= std::fabs(c);
  return e;
}

}  // namespace

void append_sample(ScalarSeries& series, const engine::InstantSample& s, std::int64_t steps, double strain_now,
                   double gamma_slide_now, int n_particles) {
  const double N = static_cast<double>(n_particles);
  series.step.push_back(steps);
  series.strain.push_back(strain_now);
  series.pxx.push_back(s.pxx);
  series.pxy.push_back(s.pxy);
  series.pyx.push_back(s.pyx);
  series.pyy.push_back(s.pyy);
  series.n_contacts.push_back(s.n_contacts);
  series.n_sliding.push_back(s.n_sliding);
  series.n_rattlers.push_back(s.n_rattlers);
  series.z_nr.push_back(s.z_nr);
  series.gamma_visc.push_back(s.gamma_visc);
  series.gamma_dashpot.push_back(s.gamma_dashpot);
  series.gamma_slide.push_back(gamma_slide_now);
  series.u2.push_back(s.sum_u2 / N);
  series.var_omega.push_back(s.var_omega);
}


Estimate closure_estimate(const ScalarSeries& s, std::size_t start, double gdot, double L) {
  const std::size_t n = s.size() > start ? s.size() - start : 0;
  if (n < 2 * analysis::kMinBlocks || !(gdot > 0.0)) return Estimate{NAN, NAN, NAN};
  // Gamma = sigma gdot L^2 in, the three channels out (docs/model.md).
  const double c = gdot * L * L;
  std::vector<double> total(n), unbalanced(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = start + k;
    total[k] = -c * s.pyx[i];
    unbalanced[k] = total[k] - s.gamma_visc[i] - s.gamma_slide[i] - s.gamma_dashpot[i];
  }
  return analysis::estimate_ratio(unbalanced.data(), total.data(), n);
}

void estimate_observables(const ScalarSeries& s, std::size_t start, const JobSpec& job, double L, Result& r) {
  using analysis::estimate_mean;
  using analysis::estimate_ratio;
  const std::size_t n = s.size() > start ? s.size() - start : 0;
  // At least 2 * kMinBlocks (8) samples for any error at all.
  if (n < 2 * analysis::kMinBlocks) return;
  auto put = [&r](const char* name, const Estimate& e) {
    if (usable(e)) r.observables[name] = e;
  };
  auto tail = [start](const std::vector<double>& v) { return v.data() + start; };
  auto mean_of = [n](const double* x) {
    double m = 0.0;
    for (std::size_t i = 0; i < n; ++i) m += x[i];
    return m / static_cast<double>(n);
  };
  const double N = static_cast<double>(job.n);
  const double gdot = job.rate;

  const std::vector<double> sigma = s.sigma();
  const Estimate e_sigma = estimate_mean(tail(sigma), n);
  put("sigma", e_sigma);  // always: it is what the stopping rule measured

  if (job.wants("flow")) {
    const std::vector<double> p = s.pressure();
    put("p", estimate_mean(tail(p), n));
    if (gdot > 0.0) put("eta", scaled(e_sigma, 1.0 / gdot));  // eta = sigma / gdot, gdot exact
    if (mean_of(tail(p)) != 0.0) put("mu_m", estimate_ratio(tail(sigma), tail(p), n));
    put("pxx", estimate_mean(tail(s.pxx), n));
    put("pyy", estimate_mean(tail(s.pyy), n));
    put("pxy", estimate_mean(tail(s.pxy), n));
    put("pyx", estimate_mean(tail(s.pyx), n));
  }

  if (job.wants("contacts")) {
    put("z", scaled(estimate_mean(tail(s.n_contacts), n), 2.0 / N));  // z = 2 N_c / N
    put("z_nr", estimate_mean(tail(s.z_nr), n));
    if (mean_of(tail(s.n_contacts)) > 0.0)
      put("sliding_fraction", estimate_ratio(tail(s.n_sliding), tail(s.n_contacts), n));
    put("rattler_fraction", scaled(estimate_mean(tail(s.n_rattlers), n), 1.0 / N));
  }

  if (job.wants("dissipation")) {
    // Gamma = sigma gdot L^2: the power the boundaries put in (docs/model.md).
    const double c = gdot * L * L;
    std::vector<double> total(s.size()), fric(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
      total[i] = c * sigma[i];
      fric[i] = total[i] - s.gamma_visc[i];
    }
    put("gamma_total", estimate_mean(tail(total), n));
    put("gamma_visc", estimate_mean(tail(s.gamma_visc), n));
    put("gamma_fric", estimate_mean(tail(fric), n));
    put("gamma_slide", estimate_mean(tail(s.gamma_slide), n));
    put("gamma_dashpot", estimate_mean(tail(s.gamma_dashpot), n));
    if (gdot > 0.0 && mean_of(tail(total)) != 0.0) put("closure", closure_estimate(s, start, gdot, L));
  }

  if (job.wants("velocities")) {
    // delta_v = sqrt(<|u|^2>), delta_omega = sqrt(<(omega - <omega>)^2>),
    // averages over particles and samples, then the root (docs/model.md).
    const double mu2 = mean_of(tail(s.u2)), mw2 = mean_of(tail(s.var_omega));
    if (mu2 > 0.0) put("delta_v", estimate_ratio(tail(s.u2), nullptr, n, 0.5));
    if (mw2 > 0.0) put("delta_omega", estimate_ratio(tail(s.var_omega), nullptr, n, 0.5));
    if (mu2 > 0.0 && mw2 > 0.0) put("dv_over_domega", estimate_ratio(tail(s.u2), tail(s.var_omega), n, 0.5));
  }
}

}  // namespace rheo
