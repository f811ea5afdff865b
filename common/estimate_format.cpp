#include "common/estimate_format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rheo {

std::string with_error(double mean, double err) {
  char buf[96];
  if (!(err > 0.0) || mean == 0.0 || !std::isfinite(mean) || !std::isfinite(err)) {
    std::snprintf(buf, sizeof buf, "%.4g ± %.2g", mean, err);
    return buf;
  }
  const double mag = std::abs(mean);
  if (mag >= 1e-2 && mag < 1e4 && err < 1e4) {
    const int decimals = std::clamp(1 - static_cast<int>(std::floor(std::log10(err))), 0, 8);
    std::snprintf(buf, sizeof buf, "%.*f ± %.*f", decimals, mean, decimals, err);
    return buf;
  }
  const int digits = static_cast<int>(std::floor(std::log10(mag)) - std::floor(std::log10(err))) + 1;
  std::snprintf(buf, sizeof buf, "%.*e ± %.1e", std::clamp(digits, 1, 8), mean, err);
  return buf;
}

}  // namespace rheo
