// Preparation (docs/model.md "Preparation"): random positions from the seed, FIRE
// on the frictionless springs. Below jamming (phi = 0.80 < phi_J ~ 0.84 for
// this 2D bidisperse mixture) the packing relaxes to zero overlap; the same
// seed gives the same bits.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "tests/unit/test_engine_support.h"
#include "tests/oracles/reference_forces.h"
#include "worker/engine/simulation.h"
#include "worker/engine/simulation_impl.h"

using namespace rheo;
using namespace rheo::engine;
using namespace rheo::engine::testing;

TEST_CASE("uniform01 maps 64-bit draws into 0 <= u < 1 with 53-bit resolution", "[engine][preparation]") {
  std::mt19937_64 rng(1);
  double lo = 1, hi = 0, sum = 0;
  for (int k = 0; k < 100000; ++k) {
    const double u = uniform01(rng);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
  }
  CHECK(lo >= 0.0);
  CHECK(hi < 1.0);
  CHECK(sum / 100000 == Approx(0.5).margin(0.005));  // mean 1/2, stderr 0.0009
  // The conversion is the top 53 bits times 2^-53, exactly.
  std::mt19937_64 a(5), b(5);
  CHECK(uniform01(a) == static_cast<double>(b() >> 11) / 9007199254740992.0);
}

TEST_CASE("box side follows from phi with N/2 small and N/2 large disks", "[engine][preparation]") {
  // phi = N/2 pi (0.25 + 0.49) / L^2.
  const double L = box_side(1000, 0.8);
  CHECK(500 * kPi * 0.74 / (L * L) == Approx(0.8).epsilon(1e-14));
}

TEST_CASE("below jamming FIRE removes every overlap", "[engine][preparation]") {
  const JobSpec job = small_job(400, 0.80, 1e-3);
  Simulation sim = Simulation::prepare(job);
  const auto& in = sim.internals();
  CHECK(sim.n() == 400);
  CHECK(sim.box() == Approx(box_side(400, 0.80)));
  CHECK(sim.strain() == 0.0);
  CHECK(sim.steps() == 0);
  int small = 0;
  for (int i = 0; i < sim.n(); ++i) {
    small += in.st.radius[i] == kRadiusSmall;
    CHECK(in.st.ux[i] == 0.0);
    CHECK(in.st.omega[i] == 0.0);
  }
  CHECK(small == 200);
  // Energy per particle below 1e-16 means overlaps below ~1e-7.
  // (fn is not the test: the affine flow already loads the dashpots.)
  const Configuration c = sim.configuration();
  for (const auto& k : c.contacts) {
    double dx, dy;
    reference_separation(c.L, c.strain, c.x[k.i], c.y[k.i], c.x[k.j], c.y[k.j], dx, dy);
    CHECK(c.radius[k.i] + c.radius[k.j] - std::hypot(dx, dy) < 3e-7);
  }
  CHECK(sim.health() == Health::ok);
}

TEST_CASE("above jamming FIRE reaches force balance", "[engine][preparation]") {
  JobSpec job = small_job(100, 0.88, 0.0);
  job.numerics.fire_ftol = 1e-9;
  Simulation sim = Simulation::prepare(job);
  const auto& st = sim.internals().st;
  // No velocities, no histories: the total force is the spring force.
  double fmax = 0;
  for (int i = 0; i < sim.n(); ++i) fmax = std::max(fmax, std::hypot(st.fx[i], st.fy[i]));
  CHECK(fmax < 1e-9);
  CHECK(sim.measure().n_contacts > 100);  // jammed: z well above 2
}

TEST_CASE("the same seed gives the same initial state bit for bit, another seed does not", "[engine][preparation]") {
  const JobSpec job = small_job(200, 0.82, 1e-3);
  const auto a = Simulation::prepare(job).save();
  const auto b = Simulation::prepare(job).save();
  CHECK(a == b);
  JobSpec other = job;
  other.seed = 2;
  CHECK(Simulation::prepare(other).save() != a);
}
