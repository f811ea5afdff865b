#pragma once
// The chi-squared distribution's upper tail, for the consistency check of
// independent runs of one point (scheduler/report_replicas.h). Computed
// here, as common/student_t.h is: the regularised incomplete gamma function
// from its series below x = a + 1 and its continued fraction (modified Lentz)
// above. Tested against tabulated critical values and the closed forms at one
// and two degrees of freedom (tests/unit/test_chi_squared.cpp).

namespace rheo {

// Regularised upper incomplete gamma function Q(a, x) = Gamma(a, x) / Gamma(a),
// a > 0, x >= 0.
double incomplete_gamma_q(double a, double x);

// P(X >= chi2) for X ~ chi-squared with `dof` > 0 degrees of freedom: the
// p-value of a chi-squared statistic (NaN for a NaN chi2 or dof <= 0).
double chi_squared_sf(double chi2, double dof);

}  // namespace rheo
