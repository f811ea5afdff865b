// measure() and stored_energy(), which produce every reported stress,
// contact number and dissipation rate, equal the all-pairs oracle of
// tests/unit/reference_observables.h to rounding, on sheared states of the
// real dynamics (histories, sliding contacts, pairs across the Lees-Edwards
// boundary at offsets beyond one box length), with and without friction.
#include <catch2/catch.hpp>

#include <cmath>

#include "tests/unit/reference_observables.h"
#include "tests/unit/test_engine_support.h"
#include "worker/engine/simulation.h"
#include "worker/engine/simulation_impl.h"

using namespace rheo::engine;
using namespace rheo::engine::testing;

namespace {

HistoryMap id_histories(const Simulation& sim) {
  HistoryMap h;
  for (const auto& e : sim.internals().nl.histories(sim.internals().st)) h[{e.a, e.b}] = e.xi;
  return h;
}

void compare_with_oracle(const rheo::JobSpec& job, int steps) {
  Simulation sim = Simulation::prepare(job);
  sim.run(steps);
  const auto& m = sim.internals();
  const HistoryMap xi = id_histories(sim);
  if (m.dyn.contact.friction()) REQUIRE(xi.size() > 50u);  // histories are really in play
  REQUIRE(sim.strain() > 1.0);  // the offset has wrapped at least once
  const ReferenceObservables ref = reference_observables(m.st, m.dyn.contact, m.dyn.zeta, xi);
  const InstantSample got = sim.measure();
  REQUIRE(ref.n_contacts > job.n / 2);  // a dense, connected packing

  // Stresses: sums of ~n_contacts terms of size k_n delta |r| ~ 1e-2, so a
  // relative 1e-12 of the largest component is rounding.
  const double scale = std::max({std::fabs(ref.pxx), std::fabs(ref.pyy), std::fabs(ref.pxy)});
  CHECK(std::fabs(got.pxx - ref.pxx) < 1e-12 * scale);
  CHECK(std::fabs(got.pyy - ref.pyy) < 1e-12 * scale);
  CHECK(std::fabs(got.pxy - ref.pxy) < 1e-12 * scale);
  CHECK(std::fabs(got.pyx - ref.pyx) < 1e-12 * scale);
  CHECK(-got.pyx > 0.0);  // sigma = -P_yx > 0 under positive shear
  CHECK(got.n_contacts == ref.n_contacts);
  CHECK(got.n_rattlers == ref.n_rattlers);
  CHECK(got.z_nr == Approx(ref.z_nr).epsilon(1e-15));
  CHECK(got.gamma_visc == Approx(ref.gamma_visc).epsilon(1e-12));
  CHECK(got.gamma_dashpot == Approx(ref.gamma_dashpot).epsilon(1e-12));
  CHECK(sim.stored_energy() == Approx(ref.stored_energy).epsilon(1e-12));
}

}  // namespace

TEST_CASE("measure() and stored_energy() equal the all-pairs oracle with friction", "[engine][measure]") {
  rheo::JobSpec job = small_job(300, 0.82, 1e-2);
  job.numerics.skin = 0.2;
  compare_with_oracle(job, 3000);  // strain 1.5
}

TEST_CASE("measure() and stored_energy() equal the all-pairs oracle without friction", "[engine][measure]") {
  rheo::JobSpec job = small_job(300, 0.84, 2e-2);
  job.model.mu = 0.0;
  compare_with_oracle(job, 1500);  // strain 1.5
}
