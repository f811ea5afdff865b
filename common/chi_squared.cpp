#include "common/chi_squared.h"

#include <cmath>
#include <limits>

namespace rheo {

namespace {

constexpr double kEps = 1e-15, kTiny = 1e-300;

// The lower function P(a, x) from its series, converging fast for x < a + 1.
double gamma_p_series(double a, double x, double front) {
  double ap = a, term = 1.0 / a, sum = term;
  for (int n = 1; n <= 100000; ++n) {
    ap += 1.0;
    term *= x / ap;
    sum += term;
    if (std::fabs(term) < std::fabs(sum) * kEps) break;
  }
  return sum * front;
}

// Q(a, x) from its continued fraction, converging fast for x > a + 1.
double gamma_q_fraction(double a, double x, double front) {
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i <= 100000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < kEps) break;
  }
  return front * h;
}

}  // namespace

double incomplete_gamma_q(double a, double x) {
  if (!(a > 0.0) || !(x >= 0.0)) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return 1.0;
  const double front = std::exp(-x + a * std::log(x) - std::lgamma(a));
  if (x < a + 1.0) return 1.0 - gamma_p_series(a, x, front);
  return gamma_q_fraction(a, x, front);
}

double chi_squared_sf(double chi2, double dof) {
  if (!(dof > 0.0) || std::isnan(chi2)) return std::numeric_limits<double>::quiet_NaN();
  return incomplete_gamma_q(0.5 * dof, chi2 > 0.0 ? 0.5 * chi2 : 0.0);
}

}  // namespace rheo
