// The blow-up detector names what went wrong (docs/model.md "Numerical
// stability"): a non-finite number, an overlap above numerics.max_overlap *
// R_small, or a particle whose kinetic energy exceeds k_n d^2. The energy
// audit's one-pass terms are measure()'s and stored_energy()'s, bit for bit.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "tests/unit/test_engine_support.h"
#include "worker/engine/simulation.h"
#include "worker/engine/simulation_impl.h"

using namespace rheo;
using namespace rheo::engine;
using namespace rheo::engine::testing;

namespace {

// Two small disks in a large box, centres `gap` apart along x.
Configuration pair(double distance, double ux0) {
  Configuration c;
  c.L = 20.0;
  c.x = {10.0, 10.0 + distance};
  c.y = {10.0, 10.0};
  c.radius = {0.5, 0.5};
  c.ux = {ux0, 0.0};
  c.uy = {0.0, 0.0};
  return c;
}

JobSpec pair_job() {
  JobSpec job = small_job(2, 0.01, 0.0);
  job.numerics.max_overlap = 0.5;  // overlap limit 0.25
  return job;
}

}  // namespace

TEST_CASE("a relaxed packing is healthy", "[engine][health]") {
  Simulation sim = Simulation::prepare(small_job(200, 0.8, 1e-3));
  sim.run(100);
  CHECK(sim.health() == Health::ok);
  CHECK(sim.health_detail() == "ok");
}

TEST_CASE("an overlap above the limit is named with its size and particle", "[engine][health]") {
  // Overlap 0.2 = 0.4 R_small: fine; 0.3 = 0.6 R_small: above 0.5.
  CHECK(Simulation::from_configuration(pair_job(), pair(0.8, 0.0)).health() == Health::ok);
  const Simulation bad = Simulation::from_configuration(pair_job(), pair(0.7, 0.0));
  CHECK(bad.health() == Health::overlap);
  CHECK_THAT(bad.health_detail(), Catch::Contains("overlap 0.6 R_small at particle 0"));
}

TEST_CASE("a runaway particle is a kinetic-energy blow-up", "[engine][health]") {
  // m = pi / 4: 0.5 m u^2 > 1 needs u > 1.6.
  CHECK(Simulation::from_configuration(pair_job(), pair(3.0, 1.5)).health() == Health::ok);
  const Simulation fast = Simulation::from_configuration(pair_job(), pair(3.0, 1.7));
  CHECK(fast.health() == Health::kinetic_energy);
  CHECK_THAT(fast.health_detail(), Catch::Contains("particle 0"));
}

TEST_CASE("a NaN anywhere is reported first, with the quantity", "[engine][health]") {
  const Simulation sim =
      Simulation::from_configuration(pair_job(), pair(3.0, std::numeric_limits<double>::quiet_NaN()));
  CHECK(sim.health() == Health::nan);
  CHECK_THAT(sim.health_detail(), Catch::Contains("non-finite ux at particle 0"));
}

TEST_CASE("numerical heating beyond the Verlet limit is caught by the energy audit", "[engine][health]") {
  // dt = 0.8 at phi = 0.84: dt omega > 2 for the stiffest modes of a packing
  // (omega up to ~sqrt(z) sqrt(k_n / m_eff) ~ 3), yet with a lenient overlap
  // threshold no single quantity explodes; the integrator pumps energy in and
  // the dissipation outgrows the boundary work.
  JobSpec job = small_job(100, 0.84, 1e-2);
  job.numerics.dt = 0.8;
  job.numerics.max_overlap = 1.0;
  Simulation hot = Simulation::prepare(job);
  Health h = Health::ok;
  for (int k = 0; k < 100 && h == Health::ok; ++k) {
    hot.run(100);
    h = hot.health();
  }
  CHECK(h == Health::energy_balance);
  CHECK_THAT(hot.health_detail(), Catch::Contains("energy balance open by"));

  // The same system at the default dt keeps its balance over as many audits.
  job.numerics.dt = 0.05;
  Simulation sound = Simulation::prepare(job);
  for (int k = 0; k < 100; ++k) {
    sound.run(100);
    REQUIRE(sound.health() == Health::ok);
  }
}

TEST_CASE("the energy audit's one-pass terms are measure()'s and stored_energy()'s, bit for bit", "[engine][health]") {
  // Sheared at 1e-2 for 600 steps: contacts of every age, sliding ones
  // included; also frictionless (no tangential force) and without dashpot.
  JobSpec full = small_job(256, 0.82, 1e-2);
  JobSpec frictionless = full;
  frictionless.model.mu = 0.0;
  JobSpec no_dashpot = full;
  no_dashpot.model.gamma_n = 0.0;
  for (const JobSpec& job : {full, frictionless, no_dashpot}) {
    Simulation sim = Simulation::prepare(job);
    for (int round = 0; round < 3; ++round) {
      sim.run(200);
      const InstantSample m = sim.measure();
      const auto a = sim.internals().audit_terms();
      REQUIRE(m.n_contacts > 100);
      CHECK(a.pyx == m.pyx);
      CHECK(a.gamma_visc == m.gamma_visc);
      CHECK(a.gamma_dashpot == m.gamma_dashpot);
      CHECK(a.stored == sim.stored_energy());
      if (job.model.gamma_n > 0.0) CHECK(a.gamma_dashpot > 0.0);
    }
  }
}
