#pragma once
// Student's t distribution, for confidence intervals from few batch means
// (worker/analysis/steady_state.h, batch_means_t). Computed here, no library: the CDF from the
// regularised incomplete beta function (continued fraction, modified Lentz),
// the quantile by bisection on the CDF. Tested against tabulated values and
// the closed forms at 1 and 2 degrees of freedom (tests/unit/test_student_t.cpp).

namespace rheo {

// Regularised incomplete beta function I_x(a, b), a, b > 0, x in [0, 1].
double incomplete_beta(double x, double a, double b);

// P(T <= t) for T ~ Student t with `dof` > 0 degrees of freedom.
double student_t_cdf(double t, double dof);

// The p-quantile of Student t with `dof` > 0 degrees of freedom, p in (0, 1):
// the t with student_t_cdf(t, dof) = p, to about 1e-12 relative.
double student_t_quantile(double p, double dof);

}  // namespace rheo
