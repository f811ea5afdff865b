// Coulomb sliding: two disks pressed together (fixed overlap) with a constant
// relative tangential velocity. The tangential spring loads until
// |F_t| = mu F_n, then stays at the cap; from then on each step dissipates
// exactly Coulomb's force times the slip, mu F_n v_t dt (contact_law.h), so
// the slide energy is the work done on the spring minus what it stores.
#include <catch2/catch.hpp>

#include <cmath>

#include "tests/unit/test_engine_support.h"
#include "worker/engine/contact_law.h"
#include "worker/engine/forces.h"

using namespace rheo;
using namespace rheo::engine;
using namespace rheo::engine::testing;

TEST_CASE("the contact law caps F_t at mu F_n and books the removed energy", "[engine][sliding]") {
  ContactParams p;  // kn 1, kt 0.5, mu 1
  p.gamma_n = 0.0;
  const double delta = 0.02, vt = 0.011, dt = 0.05;
  const double fn = p.kn * delta;
  double xi = 0.0, slide = 0.0, work = 0.0;
  int sliding_steps = 0;
  for (int k = 0; k < 2000; ++k) {
    const ContactForce c = contact_force<true, false>(p, delta, 0.0, vt, xi, dt);
    CHECK(std::fabs(c.ft) <= p.mu * fn * (1 + 1e-15));
    CHECK(c.fn == fn);
    // Work done on the spring over the step as velocity Verlet pairs it: the
    // slip v_t dt times the mean of the spring forces at both ends.
    work += p.kt * 0.5 * (xi + c.xi) * vt * dt;
    // At the cap at both ends of the step: Coulomb's force times the slip.
    if (c.sliding && std::fabs(xi) == std::fabs(c.xi)) CHECK(c.slide_energy == Approx(p.mu * fn * vt * dt).epsilon(1e-12));
    xi = c.xi;
    slide += c.slide_energy;
    sliding_steps += c.sliding;
  }
  // Loading to xi = mu F_n / k_t = 0.04 takes 0.04 / (v_t dt) = 72.7 steps:
  // 72 steps below the cap, every later one at it.
  CHECK(sliding_steps == 2000 - 72);
  CHECK(-p.kt * xi == Approx(-p.mu * fn).epsilon(1e-14));  // F_t opposes the slip
  CHECK(slide == Approx(work - 0.5 * p.kt * xi * xi).epsilon(1e-12));
  // Over the sliding time the dissipation rate is mu F_n v_t (the first,
  // partial sliding step is within one step's share, 5e-4, of that).
  const double T = 2000 * dt;
  CHECK(slide == Approx(p.mu * fn * vt * (T - 0.04 / vt)).epsilon(1e-3));
}

TEST_CASE("two pressed disks sliding past each other in the force loop", "[engine][sliding]") {
  // Disk 0 above disk 1, overlap 0.03, disk 0 moving along +x relative to 1.
  // n = (0, 1), t = (-1, 0): v_t = v_ij . t = -0.02, so xi grows negative and
  // F_t = -k_t xi > 0 along t, i.e. the force on 0 points along -x: friction
  // opposes the motion, with |F| = mu F_n once sliding.
  State s;
  s.resize(2);
  s.L = 20.0;
  for (int i = 0; i < 2; ++i) {
    s.id[i] = i;
    s.set_radius(i, 0.5);
  }
  s.x = {10.0, 10.0};
  s.y = {10.97, 10.0};
  s.ux = {0.01, -0.01};
  NeighborList nl(0.2, kRadiusLarge);
  nl.build(s, false);
  ContactParams p;
  p.gamma_n = 0.0;
  p.mu = 0.5;
  const double dt = 0.05, fn = 0.03;
  double slide = 0.0, work = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double vt = -0.02, xi = nl.xi[0];
    std::fill(s.fx.begin(), s.fx.end(), 0.0);
    std::fill(s.fy.begin(), s.fy.end(), 0.0);
    std::fill(s.torque.begin(), s.torque.end(), 0.0);
    slide += add_contact_forces(s, nl, p, dt);
    work += p.kt * 0.5 * (xi + nl.xi[0]) * vt * dt;
  }
  CHECK(nl.sliding[0] == 1);
  CHECK(s.fx[0] == Approx(-p.mu * fn).epsilon(1e-12));
  CHECK(s.fx[1] == Approx(p.mu * fn).epsilon(1e-12));
  CHECK(s.fy[0] == Approx(fn).epsilon(1e-12));
  // tau_i = -R_i F_t with F_t = mu F_n: both disks are spun the same way.
  CHECK(s.torque[0] == Approx(-0.5 * p.mu * fn).epsilon(1e-12));
  CHECK(s.torque[1] == Approx(-0.5 * p.mu * fn).epsilon(1e-12));
  CHECK(slide == Approx(work - 0.5 * p.kt * nl.xi[0] * nl.xi[0]).epsilon(1e-12));

  // Pull them apart: the contact opens and the stored spring energy is
  // dissipated too.
  const double stored = 0.5 * p.kt * nl.xi[0] * nl.xi[0];
  s.y[0] = 11.05;
  const double opened = add_contact_forces(s, nl, p, dt);
  CHECK(opened == Approx(stored).epsilon(1e-14));
  CHECK(nl.xi[0] == 0.0);
}
