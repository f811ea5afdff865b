#include "scheduler/report_format.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace rheo::report {

std::string shortest(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string fixed(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

int common_decimals(const std::vector<double>& values, int min_decimals, int max_decimals) {
  int d = min_decimals;
  for (double v : values)
    while (d < max_decimals) {
      const double back = std::strtod(fixed(v, d).c_str(), nullptr);
      if (std::abs(back - v) <= 1e-9 * std::max(1.0, std::abs(v))) break;
      ++d;
    }
  return d;
}

namespace {
// Mantissa (3 significant digits, trailing zeros dropped) and exponent.
std::pair<std::string, int> split(double x) {
  if (x == 0.0) return {"0", 0};
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2e", x);  // "3.16e-04"
  std::string s = buf;
  const auto e = s.find('e');
  std::string m = s.substr(0, e);
  const int exponent = std::atoi(s.c_str() + e + 1);
  while (m.find('.') != std::string::npos && (m.back() == '0' || m.back() == '.')) {
    const bool dot = m.back() == '.';
    m.pop_back();
    if (dot) break;
  }
  return {m, exponent};
}
}  // namespace

std::string power_of_ten(double x) {
  const auto [m, e] = split(x);
  if (m == "0") return "0";
  if (e == 0) return m;
  const std::string p = "10^{" + std::to_string(e) + "}";
  return m == "1" ? p : m == "-1" ? "-" + p : m + "×" + p;
}

std::string sci(double x) {
  const auto [m, e] = split(x);
  if (m == "0") return "0";
  char buf[16];
  std::snprintf(buf, sizeof buf, "e%+03d", e);
  return m + buf;
}

std::string sci3(double x) {
  char buf[32];
  const double a = std::fabs(x);
  std::snprintf(buf, sizeof buf, a != 0.0 && (a < 1e-2 || a >= 1e4) ? "%.2e" : "%.3g", x);
  return buf;
}

std::string shortest_or_empty(double x) { return std::isnan(x) ? std::string() : shortest(x); }

std::string percent(double fraction) { return fixed(100.0 * fraction, 1) + " %"; }

}  // namespace rheo::report
