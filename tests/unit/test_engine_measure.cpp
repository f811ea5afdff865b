// measure() and stored_energy(), which produce every reported stress,
// contact number and dissipation rate, against the all-pairs oracles of
// tests/oracles/ (written from docs/model.md, sharing no code with the
// engine's contact law, lists or loops):
//  - every component of the stress tensor, its kinetic and contact parts,
//    the contact counts and the stored energy (reference_observables.h);
//  - each dissipation channel: Gamma = sigma gdot L^2, Gamma_visc,
//    Gamma_fric = Gamma - Gamma_visc, Gamma_dashpot at an instant, and
//    Gamma_slide as the engine's slide_energy() over one step against the
//    all-pairs step of reference_step.h;
//  - the instantaneous power balance, exact for the equations of motion:
//    Gamma - Gamma_visc - Gamma_dashpot = dE/dt with every history growing
//    by v_t, dE/dt from the oracle's own forces and torques;
// on sheared states of the real dynamics (histories, sliding and sticking
// contacts, contacts across the Lees-Edwards boundary at strains beyond one
// box length), on random dense configurations with random velocities, spins
// and histories, and without friction.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>

#include "tests/oracles/reference_observables.h"
#include "tests/oracles/reference_step.h"
#include "tests/unit/test_engine_support.h"
#include "worker/engine/simulation.h"
#include "worker/engine/simulation_impl.h"
#include "worker/geometry/lees_edwards.h"

using namespace rheo::engine;
using namespace rheo::engine::testing;

namespace {

HistoryMap id_histories(const Simulation& sim) {
  HistoryMap h;
  for (const auto& e : sim.internals().nl.histories(sim.internals().st)) h[{e.a, e.b}] = e.xi;
  return h;
}

// Stress components are sums of ~n_contacts terms r_a F_b of similar size
// (order k_n delta |r| / L^2), added in another order than the oracle's (list
// order against i < j, per-particle gathers): their rounding is a few 1e-16
// of the largest component times sqrt(terms), so 1e-12 of it is rounding with
// three orders of margin (seen: at most 2e-16), while one missing or wrong
// contact term moves a component by ~1 / n_contacts of it (1e-3).
constexpr double kSumTolerance = 1e-12;

void check_stress(const InstantSample& got, const Tensor2& want) {
  const double scale = std::max({std::fabs(want.xx), std::fabs(want.yy), std::fabs(want.xy), std::fabs(want.yx)});
  REQUIRE(scale > 0.0);
  CHECK(std::fabs(got.pxx - want.xx) < kSumTolerance * scale);
  CHECK(std::fabs(got.pxy - want.xy) < kSumTolerance * scale);
  CHECK(std::fabs(got.pyx - want.yx) < kSumTolerance * scale);
  CHECK(std::fabs(got.pyy - want.yy) < kSumTolerance * scale);
}

// Everything measure() and stored_energy() report on the current state,
// against the oracle; returns the oracle for further checks.
ReferenceObservables compare_with_oracle(const Simulation& sim) {
  const auto& m = sim.internals();
  const ReferenceObservables ref =
      reference_observables(m.st, oracle_model(m.dyn.contact), m.dyn.zeta, id_histories(sim));
  const InstantSample got = sim.measure();
  INFO("strain " << sim.strain() << ", " << ref.n_contacts << " contacts, " << ref.n_across << " across y");
  check_stress(got, ref.stress);
  CHECK(got.n_contacts == ref.n_contacts);
  CHECK(got.n_rattlers == ref.n_rattlers);
  CHECK(got.z_nr == Approx(ref.z_nr).epsilon(1e-15));
  // The channels of one instant (docs/model.md "Observables"), as the runner
  // forms them from the sample: Gamma = sigma gdot L^2, sigma = -P_yx.
  const double L2 = sim.box() * sim.box();
  const double gamma = -got.pyx * m.st.rate * L2;
  const double stress_scale =
      std::max({std::fabs(ref.stress.xx), std::fabs(ref.stress.yy), std::fabs(ref.stress.yx)}) * m.st.rate * L2;
  CHECK(std::fabs(gamma - ref.gamma) < kSumTolerance * stress_scale);
  CHECK(std::fabs((gamma - got.gamma_visc) - ref.gamma_fric) < kSumTolerance * (stress_scale + ref.gamma_visc));
  CHECK(got.gamma_visc == Approx(ref.gamma_visc).epsilon(kSumTolerance));
  CHECK(got.gamma_dashpot == Approx(ref.gamma_dashpot).epsilon(kSumTolerance));
  CHECK(sim.stored_energy() == Approx(ref.stored_energy).epsilon(kSumTolerance));

  // The instantaneous power balance. Its terms (u . F, k_n delta v_n, ...)
  // cancel to the residual, so the tolerance is relative to their magnitudes:
  // rounding leaves 1e-16 to 5e-16 of power_scale (measured on these
  // states), so 1e-13 keeps a margin of 200 while a stress term or channel
  // off by one contact's share (1e-3) or a kinetic part of the wrong sign is
  // far outside.
  const double residual = gamma - got.gamma_visc - got.gamma_dashpot - ref.stored_energy_rate;
  INFO("power balance: Gamma " << gamma << ", visc " << got.gamma_visc << ", dashpot " << got.gamma_dashpot
                               << ", dE/dt " << ref.stored_energy_rate << ", scale " << ref.power_scale);
  CHECK(std::fabs(residual) < 1e-13 * ref.power_scale);
  return ref;
}

// A dense packing sheared by the real dynamics to strain 1.5.
Simulation sheared(const rheo::JobSpec& job, int steps) {
  Simulation sim = Simulation::prepare(job);
  sim.run(steps);
  REQUIRE(sim.strain() > 1.0);  // the offset has wrapped at least once
  return sim;
}

// Random positions (overlaps of every size up to whole radii), random
// velocities and spins at strain 3.37, and a random history on every listed
// pair: many of them beyond the Coulomb cap of their contact, which measure()
// must read as stored.
Simulation random_dense(double mu, std::uint64_t seed) {
  rheo::JobSpec job = small_job(300, 0.84, 0.03);
  job.model.mu = mu;
  job.numerics.skin = 0.2;
  const State s = random_sheared_state(job.n, job.phi, job.rate, 3.37, seed);
  rheo::Configuration c;
  c.L = s.L;
  c.strain = s.strain;
  c.x = s.x;
  c.y = s.y;
  c.radius = s.radius;
  c.ux = s.ux;
  c.uy = s.uy;
  c.omega = s.omega;
  Simulation sim = Simulation::from_configuration(job, c);
  auto& m = sim.internals();
  if (m.dyn.contact.friction()) {
    std::mt19937_64 rng(seed + 7);
    for (double& xi : m.nl.xi) xi = 0.4 * (uniform01(rng) - 0.5);
  }
  return sim;
}

}  // namespace

TEST_CASE("measure() equals the all-pairs oracle on a sheared packing with friction", "[engine][measure]") {
  rheo::JobSpec job = small_job(300, 0.82, 1e-2);
  job.numerics.skin = 0.2;
  const Simulation sim = sheared(job, 3000);  // strain 1.5
  REQUIRE(id_histories(sim).size() > 50u);    // histories are really in play
  const InstantSample got = sim.measure();
  CHECK(got.n_sliding > 0);                   // sliding and sticking contacts both
  CHECK(got.n_sliding < got.n_contacts);
  const ReferenceObservables ref = compare_with_oracle(sim);
  REQUIRE(ref.n_contacts > job.n / 2);  // a dense, connected packing
  CHECK(ref.n_across > 3);               // contacts through the sheared boundary
  CHECK(-got.pyx > 0.0);                 // sigma = -P_yx > 0 under positive shear
  CHECK(ref.gamma_fric > 0.0);
}

TEST_CASE("measure() equals the all-pairs oracle on a sheared packing without friction", "[engine][measure]") {
  rheo::JobSpec job = small_job(300, 0.84, 2e-2);
  job.model.mu = 0.0;
  const Simulation sim = sheared(job, 1500);  // strain 1.5
  const ReferenceObservables ref = compare_with_oracle(sim);
  REQUIRE(ref.n_contacts > job.n / 2);
  CHECK(ref.n_across > 3);
  CHECK(sim.measure().n_sliding == 0);
}

TEST_CASE("measure() equals the all-pairs oracle on random dense configurations", "[engine][measure]") {
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    for (double mu : {1.0, 0.0}) {
      INFO("seed " << seed << " mu " << mu);
      const Simulation sim = random_dense(mu, seed);
      const ReferenceObservables ref = compare_with_oracle(sim);
      REQUIRE(ref.n_contacts > 300);
      CHECK(ref.n_across > 3);
      // The kinetic part is not negligible here (velocities ~ 0.05), so the
      // comparison and the power balance see its definition and its sign.
      const double L2 = sim.box() * sim.box();
      CHECK(std::fabs(ref.kinetic.yx) * sim.internals().st.rate * L2 > 1e-9 * ref.power_scale);
    }
  }
}

TEST_CASE("the kinetic part of the stress alone: a packing without contacts", "[engine][measure]") {
  rheo::JobSpec job = small_job(100, 0.02, 0.03);
  const State s = random_sheared_state(job.n, job.phi, job.rate, 0.6, 5);
  rheo::Configuration c;
  c.L = s.L;
  c.strain = s.strain;
  // On a 10 x 10 grid of spacing L / 10 (4.8 > 1.4): no pair touches.
  for (int i = 0; i < job.n; ++i) {
    c.x.push_back((i % 10 + 0.5) * s.L / 10);
    c.y.push_back((i / 10 + 0.5) * s.L / 10);
  }
  c.radius = s.radius;
  c.ux = s.ux;
  c.uy = s.uy;
  c.omega = s.omega;
  const Simulation sim = Simulation::from_configuration(job, c);
  const ReferenceObservables ref =
      reference_observables(sim.internals().st, oracle_model(sim.internals().dyn.contact), 0.1, {});
  REQUIRE(ref.n_contacts == 0);
  CHECK(ref.contact.xx == 0.0);
  CHECK(ref.contact.yx == 0.0);
  const InstantSample got = sim.measure();
  check_stress(got, ref.kinetic);
  CHECK(got.pxy == got.pyx);  // sum m u_x u_y is symmetric
  compare_with_oracle(sim);   // the power balance with drag and the shear term only
}

TEST_CASE("Gamma_slide: the engine's sliding dissipation over a step equals the all-pairs step", "[engine][measure]") {
  rheo::JobSpec job = small_job(300, 0.82, 1e-2);
  job.numerics.skin = 0.2;
  job.model.mu = 0.3;  // more contacts at the cap
  Simulation sim = sheared(job, 3000);
  for (int round = 0; round < 3; ++round) {
    INFO("round " << round << " at strain " << sim.strain());
    sim.run(37);
    auto& m = sim.internals();
    const State before = m.st;
    const HistoryMap h = id_histories(sim);
    const double slide_before = sim.slide_energy();
    sim.step();
    const ReferenceStep ref = reference_step(before, oracle_model(m.dyn.contact), m.dyn.zeta, m.dyn.dt, h);
    const double slide = sim.slide_energy() - slide_before;

    // Sliding and sticking contacts both, and energy really dissipated.
    const int sliding = static_cast<int>(ref.contact.sliding.size());
    REQUIRE(sliding > 10);
    REQUIRE(sliding < static_cast<int>(ref.contact.contacts.size()) - 10);
    CHECK(sim.measure().n_sliding == sliding);
    std::set<std::pair<int, int>> engine_sliding;
    const State& s = m.st;
    for (int i = 0; i < s.size(); ++i)
      for (int k = m.nl.start[i]; k < m.nl.start[i + 1]; ++k)
        if (m.nl.sliding[k]) {
          const int a = s.id[i], b = s.id[m.nl.partner[k]];
          engine_sliding.insert({std::min(a, b), std::max(a, b)});
        }
    CHECK(engine_sliding == std::set<std::pair<int, int>>(ref.contact.sliding.begin(), ref.contact.sliding.end()));
    // The step's energy is a sum over ~100 resets and openings of terms
    // 0.5 k_t (xi_old + xi)(xi_trial - xi) whose inputs differ from the
    // oracle's by the rounding of another drift and force order (1e-16
    // relative; the sums agreed to 7e-14 and better): 1e-11 relative is
    // rounding with margin, one reset missed or booked with the spring-only
    // form is 1e-3 or more.
    REQUIRE(ref.contact.slide_energy > 0.0);
    // Gamma_slide over this step is slide / dt, the oracle's slide_energy / dt.
    CHECK(slide == Approx(ref.contact.slide_energy).epsilon(1e-11));

    // The step itself, particle by particle (by id; the list may have sorted).
    std::map<int, int> at;
    for (int i = 0; i < s.size(); ++i) at[s.id[i]] = i;
    const rheo::LeesEdwardsBox box(s.L, s.offset());
    double umax = 0.0;
    for (int i = 0; i < s.size(); ++i) umax = std::max(umax, std::hypot(ref.s.ux[i], ref.s.uy[i]));
    for (int q = 0; q < s.size(); ++q) {
      const int i = at[ref.s.id[q]];
      double dx = s.x[i] - ref.s.x[q], dy = s.y[i] - ref.s.y[q];
      box.minimum_image(dx, dy);
      CHECK(std::hypot(dx, dy) < 1e-12 * s.L);
      CHECK(std::fabs(s.ux[i] - ref.s.ux[q]) < 1e-12 * umax);
      CHECK(std::fabs(s.uy[i] - ref.s.uy[q]) < 1e-12 * umax);
      CHECK(std::fabs(s.omega[i] - ref.s.omega[q]) < 1e-12 * umax);
    }
    const HistoryMap after = id_histories(sim);
    CHECK(after.size() == ref.contact.histories.size());
    for (const auto& [key, xi] : ref.contact.histories) {
      const auto it = after.find(key);
      REQUIRE(it != after.end());
      CHECK(std::fabs(it->second - xi) < 1e-13);
    }
  }
}
