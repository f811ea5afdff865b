// Velocity and spin correlations (worker/analysis/correlations.h), specified
// by synthetic fields with a known correlation function and by the all-pairs
// reference.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "tests/unit/lattice_fixtures.h"
#include "tests/oracles/reference_correlations.h"
#include "worker/analysis/correlations.h"
#include "worker/bench/disordered_packing.h"

using namespace rheo;
using namespace rheo::analysis;
using rheo::oracles::layer_correlation_reference;
using rheo::oracles::radial_correlation_reference;

namespace {

// m x m particles on a square grid of spacing a = 1.1 (so |dy| < 1 keeps
// each row to itself), with u_y along every row a periodic Ornstein-Uhlenbeck
// process: a stationary Gaussian field with covariance exp(-d/xi) in the
// circular distance d, drawn exactly by its Fourier modes (circulant
// embedding): u_k = sum_q sqrt(lambda_q / m) (a_q cos + b_q sin)(2 pi q k / m),
// lambda_q the discrete Fourier transform of the covariance row.
Configuration ou_rows(int m, double xi, std::uint64_t seed) {
  const double a = 1.1;
  Configuration c;
  c.L = m * a;
  std::vector<double> lambda(m, 0.0);
  for (int q = 0; q < m; ++q)
    for (int k = 0; k < m; ++k)
      lambda[q] += std::exp(-std::min(k, m - k) * a / xi) * std::cos(2 * M_PI * q * k / m);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int j = 0; j < m; ++j) {
    std::vector<double> u(m, 0.0);
    for (int q = 0; q < m; ++q) {
      const double amp = std::sqrt(std::max(0.0, lambda[q]) / m), aq = g(rng), bq = g(rng);
      for (int k = 0; k < m; ++k) {
        const double ph = 2 * M_PI * q * k / m;
        u[k] += amp * (aq * std::cos(ph) + bq * std::sin(ph));
      }
    }
    for (int k = 0; k < m; ++k) {
      c.x.push_back((k + 0.5) * a);
      c.y.push_back((j + 0.5) * a);
      c.radius.push_back(0.5);
      c.uy.push_back(u[k]);
    }
  }
  return c;
}

}  // namespace

TEST_CASE("C_v of an Ornstein-Uhlenbeck field along x recovers its correlation length") {
  // xi = 4 on rows of 132: 120 rows x 33 correlation lengths; the fitted
  // length scatters by about 3 % at this size, the checks allow 10 %.
  const double xi = 4.0;
  const auto c = ou_rows(120, xi, 11);
  const auto cv = layer_correlation(c, c.uy);
  // The bin at x = 4.4 (pairs 4 spacings apart) holds exp(-1).
  const int k = static_cast<int>(4.4 / 0.5);
  CHECK(cv.value[k] == Approx(std::exp(-4.4 / xi)).margin(0.04));
  const auto fit = fit_exponential_decay(cv);
  REQUIRE(fit.ok);
  CHECK(fit.xi == Approx(xi).epsilon(0.10));
  CHECK(fit.xi_err > 0.0);
  CHECK(fit.xi_err < 0.1 * xi);
  CHECK(std::abs(fit.xi - xi) < 4 * fit.xi_err + 0.02 * xi);
  CHECK_FALSE(fit.box_bounded);
  // Integral of exp(-x/xi) from 0 is xi; the trapezoids stop where the noisy
  // tail first crosses zero, which cuts a few per cent.
  CHECK(fit.integral == Approx(xi).epsilon(0.10));
}

TEST_CASE("a correlation that outlives half the box is flagged box-bounded") {
  const auto c = ou_rows(60, 300.0, 5);
  const auto fit = fit_exponential_decay(layer_correlation(c, c.uy));
  CHECK(fit.box_bounded);
}

TEST_CASE("too few bins above the noise floor give no fit, with the reason") {
  const auto c = ou_rows(40, 0.2, 5);  // decays within one spacing
  const auto fit = fit_exponential_decay(layer_correlation(c, c.uy));
  CHECK_FALSE(fit.ok);
  CHECK(fit.why.find("fewer than 3 bins") != std::string::npos);
}

TEST_CASE("checkerboard spins: contacts anti-correlate exactly") {
  // omega = +-1 alternating on a square lattice: C_omega(r = 1) = -1 (the four
  // neighbours), C_omega(sqrt 2) = +1, C_omega(2) = +1.
  auto c = test::square_lattice(12);
  for (int k = 0; k < c.size(); ++k) {
    const int i = k % 12, j = k / 12;
    c.omega.push_back((i + j) % 2 == 0 ? 1.0 : -1.0);
  }
  const auto f = radial_correlation(c, c.omega);
  auto at = [&](double r) { return f.value[static_cast<int>(r / f.bin_width)]; };
  CHECK(at(1.0) == Approx(-1.0));
  CHECK(at(std::sqrt(2.0)) == Approx(1.0));
  CHECK(at(2.0) == Approx(1.0));
  CHECK(f.count[static_cast<int>(0.5 / f.bin_width)] == 0.0);  // no pairs closer than 1
}

TEST_CASE("fast correlations equal the all-pairs reference, across a sheared boundary") {
  for (double strain : {0.0, 1.37}) {
    INFO("strain " << strain);
    const auto c = bench::disordered_packing(500, 0.82, 3, strain);
    CorrelationOptions o;
    o.radial_max = 6.0;
    const auto fast = layer_correlation(c, c.uy, o), ref = layer_correlation_reference(c, c.uy, o);
    REQUIRE(fast.bins() == ref.bins());
    for (int k = 0; k < fast.bins(); ++k) {
      CHECK(fast.count[k] == ref.count[k]);
      CHECK(fast.value[k] == Approx(ref.value[k]).margin(1e-12));
      CHECK(fast.err[k] == Approx(ref.err[k]).margin(1e-12));
    }
    const auto rf = radial_correlation(c, c.omega, o), rr = radial_correlation_reference(c, c.omega, o);
    REQUIRE(rf.bins() == rr.bins());
    double pairs = 0;
    for (int k = 0; k < rf.bins(); ++k) {
      CHECK(rf.count[k] == rr.count[k]);
      CHECK(rf.value[k] == Approx(rr.value[k]).margin(1e-12));
      pairs += rf.count[k];
    }
    CHECK(pairs > 500 * 20);  // the comparison covers many pairs
  }
}

TEST_CASE("correlations need velocities and spins") {
  auto c = test::square_lattice(6);
  CHECK_THROWS_WITH(compute_correlations(c), Catch::Contains("uy"));
  c.uy.assign(c.size(), 0.0);
  CHECK_THROWS_WITH(compute_correlations(c), Catch::Contains("omega"));
}
