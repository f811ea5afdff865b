// Two-disk head-on collision with the linear spring-dashpot. With x = delta
// the overlap and m_eff = m_i m_j / (m_i + m_j) the contact obeys
//   m_eff x'' = -k_n x - gamma_n x',
// a damped oscillator with omega_0^2 = k_n / m_eff and damping ratio
// beta = gamma_n / (2 sqrt(k_n m_eff)). Starting at x = 0 with x' = v_in it
// returns to x = 0 after half a damped period pi / omega_d, omega_d =
// omega_0 sqrt(1 - beta^2), with x' = -v_in exp(-beta omega_0 pi / omega_d):
//   e = exp(-pi beta / sqrt(1 - beta^2)).
// F_n is not clipped, so the collision ends at delta = 0 (where F_n =
// -gamma_n v_n is slightly attractive), not where F_n = 0; after that the
// pair feels no force, so e is the ratio of the final to the initial
// relative speed.
#include <catch2/catch.hpp>

#include <cmath>

#include "tests/unit/test_engine_support.h"
#include "worker/engine/simulation.h"

using namespace rheo;
using namespace rheo::engine;
using namespace rheo::engine::testing;

namespace {

double restitution(double gamma_n, double R1, double R2, double v_in, double dt) {
  JobSpec job = small_job(2, 0.01, 0.0);
  job.model.gamma_n = gamma_n;
  job.model.mu = 0.0;
  job.model.zeta = 0.0;
  job.numerics.dt = dt;
  Configuration c;
  c.L = 20.0;
  c.x = {10.0 - R1 - 0.01, 10.0 + R2 + 0.01};
  c.y = {10.0, 10.0};
  c.radius = {R1, R2};
  c.ux = {0.5 * v_in, -0.5 * v_in};
  c.uy = {0.0, 0.0};
  Simulation sim = Simulation::from_configuration(job, c);
  const double t_end = 0.02 / v_in + 30.0;  // approach, contact (~2-3), then separation
  while (sim.time() < t_end) sim.step();
  const Configuration out = sim.configuration();
  REQUIRE(out.contacts.empty());
  REQUIRE(out.x[1] - out.x[0] > R1 + R2);
  return (out.ux[1] - out.ux[0]) / v_in;
}

double analytic_e(double gamma_n, double R1, double R2) {
  const double m1 = kPi * R1 * R1, m2 = kPi * R2 * R2;
  const double m_eff = m1 * m2 / (m1 + m2);
  const double beta = gamma_n / (2.0 * std::sqrt(1.0 * m_eff));
  return std::exp(-kPi * beta / std::sqrt(1.0 - beta * beta));
}

}  // namespace

TEST_CASE("head-on restitution equals the damped-oscillator value", "[engine][collision]") {
  // gamma_n = 0.1 (the paper's), small-small pair: beta = 0.0798, e = 0.7777.
  CHECK(analytic_e(0.1, 0.5, 0.5) == Approx(0.7777).epsilon(1e-3));
  CHECK(restitution(0.1, 0.5, 0.5, 0.1, 1e-3) == Approx(analytic_e(0.1, 0.5, 0.5)).margin(1e-3));
  // A stronger dashpot and an unequal pair (reduced mass enters).
  CHECK(restitution(0.5, 0.5, 0.7, 0.1, 1e-3) == Approx(analytic_e(0.5, 0.5, 0.7)).margin(1e-3));
}

TEST_CASE("the linear model's restitution does not depend on the impact speed", "[engine][collision]") {
  const double e1 = restitution(0.3, 0.7, 0.7, 0.01, 1e-3);
  const double e2 = restitution(0.3, 0.7, 0.7, 0.2, 1e-3);
  CHECK(e1 == Approx(analytic_e(0.3, 0.7, 0.7)).margin(1e-3));
  CHECK(e1 == Approx(e2).margin(1e-3));
}

TEST_CASE("without a dashpot the collision is elastic", "[engine][collision]") {
  CHECK(restitution(0.0, 0.5, 0.7, 0.1, 1e-3) == Approx(1.0).margin(1e-6));
}
