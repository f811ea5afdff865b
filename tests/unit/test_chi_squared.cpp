// The chi-squared upper tail (common/chi_squared.h) against tabulated
// critical values (e.g. Abramowitz & Stegun, table 26.8, or any statistics
// table: the chi2 exceeded with probability p) and the closed forms at two
// degrees of freedom (exp(-x / 2)) and one (erfc(sqrt(x / 2))).
#include <catch2/catch.hpp>

#include <cmath>

#include "common/chi_squared.h"

using namespace rheo;

TEST_CASE("the chi-squared tail has its closed forms at one and two dof", "[chi_squared]") {
  for (double x : {0.0, 0.01, 0.5, 1.0, 2.0, 3.0, 7.5, 20.0, 60.0}) {
    INFO("x = " << x);
    CHECK(chi_squared_sf(x, 2.0) == Approx(std::exp(-0.5 * x)).epsilon(1e-12));
    CHECK(chi_squared_sf(x, 1.0) == Approx(std::erfc(std::sqrt(0.5 * x))).epsilon(1e-12));
  }
}

TEST_CASE("chi-squared critical values are the tabulated ones", "[chi_squared]") {
  struct Row {
    double dof, chi2, p;
  };
  const Row table[] = {{1, 3.841459, 0.05},  {4, 9.487729, 0.05},  {7, 14.06714, 0.05}, {7, 18.47531, 0.01},
                       {10, 23.20925, 0.01}, {30, 43.77297, 0.05}, {3, 0.3518463, 0.95}, {15, 7.260944, 0.95}};
  for (const Row& r : table) {
    INFO("dof " << r.dof << ", chi2 " << r.chi2);
    CHECK(chi_squared_sf(r.chi2, r.dof) == Approx(r.p).epsilon(1e-5));
  }
}

TEST_CASE("the incomplete gamma function is 1 at 0 and tends to 0", "[chi_squared]") {
  CHECK(incomplete_gamma_q(2.5, 0.0) == 1.0);
  CHECK(incomplete_gamma_q(2.5, 200.0) < 1e-80);
  // Q(1, x) = exp(-x): both branches of the computation (x below and above a + 1).
  for (double x : {0.3, 1.9, 2.1, 9.0}) CHECK(incomplete_gamma_q(1.0, x) == Approx(std::exp(-x)).epsilon(1e-13));
  CHECK(std::isnan(chi_squared_sf(1.0, 0.0)));
}
