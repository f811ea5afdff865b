// Steady simple shear at phi = 0.80, mu = 1 (the paper's model, N = 400):
//  - the stress sign: sigma = -P_yx > 0 for gdot > 0;
//  - the macroscopic friction mu_m = sigma / p lies between 0.2 and 0.5 (the
//    paper reports 0.29-0.31 for N = 10000);
//  - the power balance closes: the work the boundaries do, sigma gdot L^2,
//    equals drag + dashpot + sliding dissipation (docs/model.md "Observables"),
//    |closure| below 2 % and within three of its standard errors (batch
//    means over the steady state);
//  - and, sample by sample, the exact energy balance of the discrete model:
//    over each sampling interval the boundary work (trapezoid rule) equals
//    the dissipated energy plus the change of the stored energy (kinetic,
//    rotational, normal and tangential springs), to O(dt) discretisation
//    terms, far tighter than the fluctuating closure.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "common/job_spec.h"
#include "worker/engine/simulation.h"
#include "worker/engine/simulation_impl.h"
#include "worker/geometry/lees_edwards.h"

using namespace rheo;
using namespace rheo::engine;

namespace {

struct BatchMean {
  double mean, stderr_;
};

// Mean and batch-means standard error (20 batches).
BatchMean batch_mean(const std::vector<double>& v) {
  const int nb = 20;
  const std::size_t per = v.size() / nb;
  std::vector<double> b(nb, 0.0);
  double mean = 0.0;
  for (int k = 0; k < nb; ++k) {
    for (std::size_t q = 0; q < per; ++q) b[k] += v[k * per + q];
    b[k] /= per;
    mean += b[k] / nb;
  }
  double var = 0.0;
  for (double x : b) var += (x - mean) * (x - mean);
  return {mean, std::sqrt(var / (nb - 1) / nb)};
}


}  // namespace

TEST_CASE("steady shear: stress sign, mu_m and the power balance", "[engine][validation]") {
  JobSpec job;
  job.n = 400;
  job.phi = 0.80;
  job.rate = 1e-3;
  Simulation sim = Simulation::prepare(job);
  const double L2 = sim.box() * sim.box();
  const int every = 20;  // steps between samples (strain 1e-3)
  const double interval = every * sim.dt();
  sim.run(static_cast<std::int64_t>(2.0 / (job.rate * sim.dt())));  // transient: strain 2

  std::vector<double> sigma, p, gamma, closure, balance;
  double slide_before = sim.slide_energy();
  double stored_before = sim.stored_energy();
  InstantSample before = sim.measure();
  while (sim.strain() < 12.0) {
    sim.run(every);
    REQUIRE(sim.health() == Health::ok);
    const InstantSample m = sim.measure();
    const double s = -m.pyx;
    const double g = s * job.rate * L2;
    const double slide_rate = (sim.slide_energy() - slide_before) / interval;
    slide_before = sim.slide_energy();
    sigma.push_back(s);
    p.push_back(0.5 * (m.pxx + m.pyy));
    gamma.push_back(g);
    closure.push_back(g - m.gamma_visc - m.gamma_dashpot - slide_rate);
    const double stored = sim.stored_energy();
    const double g_trap = -0.5 * (m.pyx + before.pyx) * job.rate * L2;
    const double visc_trap = 0.5 * (m.gamma_visc + before.gamma_visc);
    const double dash_trap = 0.5 * (m.gamma_dashpot + before.gamma_dashpot);
    balance.push_back(g_trap - visc_trap - dash_trap - slide_rate - (stored - stored_before) / interval);
    stored_before = stored;
    before = m;
  }
  const BatchMean s = batch_mean(sigma), pr = batch_mean(p), g = batch_mean(gamma), c = batch_mean(closure);
  INFO("sigma " << s.mean << " +- " << s.stderr_ << ", p " << pr.mean << ", mu_m " << s.mean / pr.mean);
  INFO("Gamma " << g.mean << ", closure " << c.mean / g.mean << " +- " << c.stderr_ / g.mean);
  CHECK(s.mean > 5 * s.stderr_);
  CHECK(s.mean / pr.mean > 0.2);
  CHECK(s.mean / pr.mean < 0.5);
  CHECK(std::fabs(c.mean / g.mean) < 0.02);
  CHECK(std::fabs(c.mean) < 3 * c.stderr_ + 1e-3 * g.mean);
  const BatchMean b = batch_mean(balance);
  INFO("exact balance " << b.mean / g.mean << " +- " << b.stderr_ / g.mean);
  CHECK(std::fabs(b.mean / g.mean) < 1e-3);
}
