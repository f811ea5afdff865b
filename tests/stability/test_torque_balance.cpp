// Why the mean stress is symmetric, and how far from exactly (the allowance
// the suite's pxy ~ pyx check uses). For a contact, r_ij = |r| n and the force
// on i is F_n n + F_t t with n x t = 1, so the contact's share of
// L^2 (P_xy - P_yx) is |r| F_t = (R_i + R_j) F_t - delta F_t. The torques it
// exerts sum to -(R_i + R_j) F_t (docs/model.md: tau_i = -R_i F_t, tau_j = -R_j F_t).
// Hence, with the kinetic part symmetric,
//     L^2 (P_xy - P_yx) = -T_total - sum_contacts delta F_t ,
// and in steady state <T_total> = d<sum I omega>/dt = 0: the mean antisymmetric
// stress equals the lever-arm term -<sum delta F_t> / L^2, small because
// delta << d. This test checks that identity on the engine and that the term
// stays below 1 % of p over the suite's range (phi <= 0.90, mu <= 10,
// kt <= kn, rate <= 0.1).
#include <catch2/catch.hpp>

#include <iostream>

#include "stability_checks.h"
#include "worker/analysis/steady_state.h"
#include "worker/engine/simulation.h"

namespace {

using rheo::engine::Simulation;

// Overlap of contact k from the geometry: the nearest Lees-Edwards image.
double overlap(const rheo::Configuration& c, const rheo::Contact& k) {
  const double L = c.L;
  const double s = (c.strain - std::floor(c.strain)) * L;
  double best = 1e300;
  for (int iy = -1; iy <= 1; ++iy)
    for (int sign = -1; sign <= 1; sign += 2) {
      double dx = c.x[k.i] - c.x[k.j] + sign * iy * s;
      const double dy = c.y[k.i] - c.y[k.j] + iy * L;
      dx -= L * std::round(dx / L);
      best = std::min(best, std::hypot(dx, dy));
    }
  return c.radius[k.i] + c.radius[k.j] - best;
}

struct Balance {
  rheo::Estimate antisym;   // P_xy - P_yx
  rheo::Estimate lever;     // -sum delta F_t / L^2
  rheo::Estimate p;
  rheo::Estimate torque;    // (P_xy - P_yx) - lever = -T_total / L^2, zero in the mean
};

Balance measure_balance(rheo::JobSpec job, double strain_transient, double strain_measure) {
  Simulation sim = Simulation::prepare(job);
  const double per_strain = 1.0 / (job.rate * job.numerics.dt);
  sim.run(static_cast<std::int64_t>(strain_transient * per_strain));
  const int every = std::max(1, static_cast<int>(0.01 * per_strain));
  const int samples = static_cast<int>(strain_measure / 0.01);
  std::vector<double> a, l, p, t;
  for (int k = 0; k < samples; ++k) {
    sim.run(every);
    const auto m = sim.measure();
    const rheo::Configuration c = sim.configuration();
    double sum = 0.0;
    for (const rheo::Contact& ct : c.contacts) sum += overlap(c, ct) * ct.ft;
    a.push_back(m.pxy - m.pyx);
    l.push_back(-sum / (c.L * c.L));
    p.push_back(0.5 * (m.pxx + m.pyy));
    t.push_back(a.back() - l.back());
  }
  return {rheo::analysis::estimate_mean(a.data(), a.size()), rheo::analysis::estimate_mean(l.data(), l.size()),
          rheo::analysis::estimate_mean(p.data(), p.size()), rheo::analysis::estimate_mean(t.data(), t.size())};
}

}  // namespace

TEST_CASE("mean antisymmetric stress equals the lever-arm term and stays below 1 % of p", "[stability]") {
  struct C {
    double phi, rate, mu, kt;
  };
  for (const C c : {C{0.80, 1e-2, 1.0, 0.5}, C{0.90, 1e-1, 10.0, 1.0}, C{0.90, 1e-2, 1.0, 0.5}}) {
    rheo::JobSpec job = stability::base_job(c.phi, c.rate, 1.0);
    job.model.mu = c.mu;
    job.model.kt = c.kt;
    const Balance b = measure_balance(job, 2.0, 20.0);
    std::cout << "phi " << c.phi << " rate " << c.rate << " mu " << c.mu << " kt " << c.kt << ": pxy-pyx "
              << b.antisym.mean << " +- " << b.antisym.stderr_ << ", lever term " << b.lever.mean << " +- "
               << b.lever.stderr_ << ", torque/L^2 " << b.torque.mean << " +- " << b.torque.stderr_ << ", p " << b.p.mean << "\n";
    INFO("phi " << c.phi << " rate " << c.rate << " mu " << c.mu << " kt " << c.kt);
    // The difference is the instantaneous torque, whose mean vanishes in steady state.
    CHECK(std::fabs(b.torque.mean) <= 4 * b.torque.stderr_);
    CHECK(std::fabs(b.lever.mean) < 0.01 * b.p.mean);
  }
}
