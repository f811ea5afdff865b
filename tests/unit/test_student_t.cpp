// Student t quantiles (common/student_t.h) against tabulated values
// (e.g. Abramowitz & Stegun, table 26.10, six digits) and the closed forms at
// one degree of freedom (Cauchy: tan(pi (p - 1/2))) and two
// ((2p - 1) / sqrt(2 p (1 - p))).
#include <catch2/catch.hpp>

#include <cmath>

#include "common/student_t.h"

using namespace rheo;

TEST_CASE("the incomplete beta function has its closed forms", "[student_t]") {
  for (double x : {0.01, 0.3, 0.5, 0.77, 0.999}) {
    INFO("x = " << x);
    CHECK(incomplete_beta(x, 1.0, 1.0) == Approx(x).epsilon(1e-13));
    CHECK(incomplete_beta(x, 3.0, 1.0) == Approx(x * x * x).epsilon(1e-13));
    CHECK(incomplete_beta(x, 2.5, 7.0) == Approx(1.0 - incomplete_beta(1.0 - x, 7.0, 2.5)).epsilon(1e-12));
  }
  CHECK(incomplete_beta(0.0, 2.0, 3.0) == 0.0);
  CHECK(incomplete_beta(1.0, 2.0, 3.0) == 1.0);
}

TEST_CASE("t quantiles are the tabulated ones", "[student_t]") {
  struct Row {
    double dof, p, t;
  };
  const Row table[] = {{5, 0.975, 2.570582}, {9, 0.975, 2.262157}, {10, 0.95, 1.812461}, {15, 0.975, 2.131450},
                       {30, 0.995, 2.749996}, {20, 0.99, 2.527977}, {4, 0.90, 1.533206}, {3, 0.95, 2.353363}};
  for (const Row& r : table) {
    INFO("dof " << r.dof << ", p " << r.p);
    CHECK(student_t_quantile(r.p, r.dof) == Approx(r.t).epsilon(1e-6));
    CHECK(student_t_quantile(1.0 - r.p, r.dof) == Approx(-r.t).epsilon(1e-6));
    CHECK(student_t_cdf(r.t, r.dof) == Approx(r.p).epsilon(1e-6));
  }
}

TEST_CASE("t quantiles at one and two degrees of freedom are the closed forms", "[student_t]") {
  const double pi = std::acos(-1.0);
  for (double p : {0.6, 0.8413447460685429, 0.95, 0.999}) {
    INFO("p = " << p);
    CHECK(student_t_quantile(p, 1.0) == Approx(std::tan(pi * (p - 0.5))).epsilon(1e-10));
    CHECK(student_t_quantile(p, 2.0) == Approx((2 * p - 1) / std::sqrt(2 * p * (1 - p))).epsilon(1e-10));
  }
}

TEST_CASE("t quantiles tend to the Gaussian one and are NaN outside (0, 1)", "[student_t]") {
  // Phi(1) = 0.8413447: the one-sigma quantile of the Gaussian is 1.
  CHECK(student_t_quantile(0.8413447460685429, 1e7) == Approx(1.0).epsilon(1e-6));
  CHECK(student_t_quantile(0.5, 7.0) == 0.0);
  CHECK(std::isnan(student_t_quantile(0.0, 5.0)));
  CHECK(std::isnan(student_t_quantile(1.0, 5.0)));
  CHECK(std::isnan(student_t_quantile(0.9, 0.0)));
}
