#include "worker/analysis/connectivity.h"

#include <algorithm>
#include <cmath>

#include "worker/analysis/pair_search.h"
#include "worker/geometry/lees_edwards.h"

namespace rheo::analysis {

namespace {

template <class PairLoop>
std::vector<double> average_over_neighbourhood(const Configuration& c, const std::vector<int>& z,
                                               PairLoop&& loop) {
  const int n = c.size();
  std::vector<double> sum(n), count(n, 1.0);
  for (int i = 0; i < n; ++i) sum[i] = z[i];  // i itself included
  loop([&](int i, int j, double, double) {
    sum[i] += z[j], sum[j] += z[i];
    count[i] += 1.0, count[j] += 1.0;
  });
  for (int i = 0; i < n; ++i) sum[i] /= count[i];
  return sum;
}

}  // namespace

std::vector<double> coarse_grained_contacts(const Configuration& c, const std::vector<int>& z,
                                            double radius) {
  CellGrid grid(c, radius);
  return average_over_neighbourhood(c, z, [&](auto&& f) { grid.for_each_pair_within(f); });
}

BinnedFunction q_histogram(const Configuration& c, const std::vector<double>& q,
                           const ConnectivityOptions& o) {
  const int nb = std::max(1, static_cast<int>(std::round(o.q_max / o.bin_width)));
  const int bands = std::max(1, o.bands);
  const auto box = LeesEdwardsBox::of(c);
  std::vector<double> h(nb * bands, 0.0), nband(bands, 0.0);
  for (int i = 0; i < c.size(); ++i) {
    double x = c.x[i], y = c.y[i];
    box.wrap(x, y);
    const int b = std::min(bands - 1, static_cast<int>(y / c.L * bands));
    // Nudge by a relative 1e-9: q is a ratio of integers, and a value on a bin
    // edge (q = 3 exactly) must not fall below it by rounding.
    const int k = std::clamp(static_cast<int>(std::floor(q[i] / o.bin_width + 1e-9)), 0, nb - 1);
    h[b * nb + k] += 1.0;
    nband[b] += 1.0;
  }
  BinnedFunction out;
  out.bin_width = o.bin_width;
  const double n = c.size();
  for (int k = 0; k < nb; ++k) {
    double total = 0;
    std::vector<double> per_band;
    for (int b = 0; b < bands; ++b) {
      total += h[b * nb + k];
      if (nband[b] > 0) per_band.push_back(h[b * nb + k] / (nband[b] * o.bin_width));
    }
    out.x.push_back((k + 0.5) * o.bin_width);
    out.count.push_back(total);
    out.value.push_back(n > 0 ? total / (n * o.bin_width) : 0.0);
    double err = 0;
    const int m = static_cast<int>(per_band.size());
    if (m >= 2) {
      double mean = 0, var = 0;
      for (double v : per_band) mean += v / m;
      for (double v : per_band) var += (v - mean) * (v - mean) / (m - 1);
      err = std::sqrt(var / m);
    }
    out.err.push_back(err);
  }
  return out;
}

BinnedFunction connectivity_histogram(const Configuration& c, const ContactNetwork& net,
                                      const ConnectivityOptions& o) {
  return q_histogram(c, coarse_grained_contacts(c, contact_numbers(net), o.radius), o);
}

}  // namespace rheo::analysis
