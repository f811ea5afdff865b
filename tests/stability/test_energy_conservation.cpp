// Energy conservation with all dissipation off: no drag (zeta = 0),
// no dashpot (gamma_n = 0), no shear (rate 0) and friction so large that no
// contact ever slides (mu = 1e3). The only energy that may leave the
// mechanical energy E = kinetic + k_n delta^2/2 + k_t xi^2/2 is the tangential
// spring energy of contacts that open, which docs/model.md books as frictional
// dissipation in slide_energy(). So E(t) + W_slide(t) = E(0) up to the
// integrator's error. Velocity Verlet has no secular drift for smooth forces
// and an O(dt^2) energy error; contacts that open and close make the forces
// only piecewise smooth, so the error wanders a little, but stays O(dt^2).
// The figure of merit is the rms over time of (E + W - E0)/E0, averaged over
// four random kicks (the maximum of one run is too noisy to show a power law).
// Expected (measured on this engine, see the printout): ~1e-3 at dt = 0.05
// (t_c / 40) with kt = kn/2; the test allows 1e-2, and requires the error to
// fall by at least 8 from dt = 0.1 to 0.025 (order >= 1.5; 16 for exact dt^2).
#include <catch2/catch.hpp>

#include <algorithm>
#include <iostream>
#include <random>

#include "energy_bookkeeping.h"
#include "worker/engine/simulation.h"

namespace {

using rheo::engine::Simulation;

rheo::JobSpec conservative_job(double kt, double dt) {
  rheo::JobSpec j;
  j.phi = 0.86;  // above jamming: every particle in contact, springs loaded
  j.rate = 0.0;
  j.n = 100;
  j.seed = 5;
  j.model.zeta = 0.0;
  j.model.gamma_n = 0.0;
  j.model.mu = 1e3;
  j.model.kt = kt;
  j.numerics.dt = dt;
  return j;
}

// The prepared packing is at rest in a minimum; kick it with random
// velocities and spins of kinetic energy a few times the elastic energy, so
// contacts open and close.
rheo::Configuration kicked(const rheo::JobSpec& job, std::uint64_t kick) {
  rheo::Configuration c = Simulation::prepare(job).configuration();
  std::mt19937_64 rng(kick);
  std::normal_distribution<double> g(0.0, 1.0);
  c.ux.resize(c.size());
  c.uy.resize(c.size());
  c.omega.resize(c.size());
  for (int i = 0; i < c.size(); ++i) {
    c.ux[i] = 0.01 * g(rng);
    c.uy[i] = 0.01 * g(rng);
    c.omega[i] = 0.02 * g(rng);
  }
  return c;
}

struct Drift {
  double rms_rel = 0.0;         // rms over time of (E + W_slide - E0) / E0
  double min_slide_step = 0.0;  // smallest increment of W_slide (must be >= 0)
};

Drift run(double kt, double dt, double time, std::uint64_t kick) {
  const rheo::JobSpec job = conservative_job(kt, dt);
  Simulation sim = Simulation::from_configuration(job, kicked(job, kick));
  Drift d;
  auto energy = [&] {
    const rheo::Configuration c = sim.configuration();
    return stability::kinetic_energy(c) + stability::elastic_energy(c, job.model);
  };
  const double e0 = energy() + sim.slide_energy();
  const std::int64_t steps = static_cast<std::int64_t>(time / dt + 0.5);
  const std::int64_t every = std::max<std::int64_t>(1, steps / 200);
  double last_slide = sim.slide_energy(), sum2 = 0.0;
  int samples = 0;
  for (std::int64_t s = 0; s < steps; s += every) {
    sim.run(every);
    REQUIRE(sim.health() == rheo::engine::Health::ok);
    const double w = sim.slide_energy();
    d.min_slide_step = std::min(d.min_slide_step, w - last_slide);
    last_slide = w;
    const double rel = (energy() + w - e0) / e0;
    sum2 += rel * rel;
    ++samples;
  }
  d.rms_rel = std::sqrt(sum2 / samples);
  return d;
}

}  // namespace

TEST_CASE("without dissipation, E + W_slide is conserved with an O(dt^2) error", "[stability]") {
  const double time = 500.0;  // 10^4 steps at dt = 0.05
  for (double kt : {0.0, 0.5}) {
    double err[3] = {0, 0, 0};
    const double dts[3] = {0.1, 0.05, 0.025};
    for (int k = 0; k < 3; ++k)
      for (std::uint64_t kick = 1; kick <= 4; ++kick) {
        const Drift d = run(kt, dts[k], time, kick);
        err[k] += d.rms_rel / 4;
        // Opening contacts only ever remove energy: W_slide never decreases.
        CHECK(d.min_slide_step >= 0.0);
      }
    std::cout << "kt " << kt << ": rms rel energy error dt 0.1: " << err[0] << ", dt 0.05: " << err[1]
              << ", dt 0.025: " << err[2] << " (ratio 0.1/0.025: " << err[0] / err[2] << ")\n";
    INFO("kt " << kt << " dt 0.1: " << err[0] << " dt 0.05: " << err[1] << " dt 0.025: " << err[2]);
    CHECK(err[1] < 1e-2);
    CHECK(err[0] / err[2] > 8.0);
  }
}
