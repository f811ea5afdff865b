#include "tests/oracles/reference_correlations.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tests/oracles/reference_forces.h"

namespace rheo::oracles {

namespace {

struct PairSeparation {
  int i, j;
  double dx, dy;
};

// Every pair i < j with its minimum-image separation r_i - r_j.
std::vector<PairSeparation> all_pairs(const Configuration& c) {
  std::vector<PairSeparation> out;
  for (int i = 0; i < c.size(); ++i)
    for (int j = i + 1; j < c.size(); ++j) {
      PairSeparation p{i, j, 0.0, 0.0};
      reference_separation(c.L, c.strain, c.x[i], c.y[i], c.x[j], c.y[j], p.dx, p.dy);
      out.push_back(p);
    }
  return out;
}

// The horizontal band of each particle, from its y folded into [0, L).
std::vector<int> bands_of(const Configuration& c, int bands) {
  std::vector<int> band(c.size());
  for (int i = 0; i < c.size(); ++i) {
    const double y = c.y[i] - c.L * std::floor(c.y[i] / c.L);
    band[i] = std::min(bands - 1, static_cast<int>(std::floor(y / c.L * bands)));
  }
  return band;
}

// (pair, distance) -> the binned correlation with band errors.
BinnedFunction binned(const Configuration& c, const std::vector<double>& f, int bands_wanted, int nbins,
                      double width, const std::vector<std::pair<PairSeparation, double>>& pairs) {
  if (static_cast<int>(f.size()) != c.size()) throw std::invalid_argument("reference correlation: field size");
  const int bands = std::max(1, bands_wanted);
  const std::vector<int> band = bands_of(c, bands);
  std::vector<double> f2_band(bands, 0.0), n_band(bands, 0.0);
  double f2 = 0.0;
  for (int i = 0; i < c.size(); ++i) {
    f2_band[band[i]] += f[i] * f[i];
    n_band[band[i]] += 1.0;
    f2 += f[i] * f[i];
  }
  const double mean_f2 = f2 / c.size();
  std::vector<std::vector<double>> sum(bands, std::vector<double>(nbins, 0.0)), cnt = sum;
  for (const auto& [p, d] : pairs) {
    const int bin = static_cast<int>(std::floor(d / width));
    if (bin >= nbins) continue;
    sum[band[p.i]][bin] += f[p.i] * f[p.j];
    cnt[band[p.i]][bin] += 1.0;
  }
  BinnedFunction out;
  out.bin_width = width;
  for (int bin = 0; bin < nbins; ++bin) {
    double s = 0.0, n = 0.0;
    std::vector<double> est;
    for (int b = 0; b < bands; ++b) {
      s += sum[b][bin];
      n += cnt[b][bin];
      if (cnt[b][bin] > 0 && f2_band[b] > 0) est.push_back(sum[b][bin] / cnt[b][bin] / (f2_band[b] / n_band[b]));
    }
    out.x.push_back((bin + 0.5) * width);
    out.count.push_back(n);
    out.value.push_back(n > 0 && mean_f2 > 0 ? s / n / mean_f2 : 0.0);
    double err = 0.0;
    if (est.size() >= 2) {
      double mean = 0.0, var = 0.0;
      for (double v : est) mean += v;
      mean /= static_cast<double>(est.size());
      for (double v : est) var += (v - mean) * (v - mean);
      var /= static_cast<double>(est.size() - 1);
      err = std::sqrt(var / static_cast<double>(est.size()));
    }
    out.err.push_back(err);
  }
  return out;
}

}  // namespace

BinnedFunction layer_correlation_reference(const Configuration& c, const std::vector<double>& f,
                                           const CorrelationOptions& o) {
  std::vector<std::pair<PairSeparation, double>> pairs;
  for (const auto& p : all_pairs(c))
    if (std::fabs(p.dy) < o.layer_half_height) pairs.push_back({p, std::fabs(p.dx)});
  const int nbins = std::max(1, static_cast<int>(std::floor(0.5 * c.L / o.bin_width)));
  return binned(c, f, o.bands, nbins, o.bin_width, pairs);
}

BinnedFunction radial_correlation_reference(const Configuration& c, const std::vector<double>& f,
                                            const CorrelationOptions& o) {
  const double range = std::min(o.radial_max, 0.5 * c.L);
  std::vector<std::pair<PairSeparation, double>> pairs;
  for (const auto& p : all_pairs(c)) {
    const double r = std::sqrt(p.dx * p.dx + p.dy * p.dy);
    if (r < range) pairs.push_back({p, r});
  }
  const int nbins = std::max(1, static_cast<int>(std::floor(range / o.radial_bin_width)));
  return binned(c, f, o.bands, nbins, o.radial_bin_width, pairs);
}

std::vector<double> coarse_grained_contacts_reference(const Configuration& c, const std::vector<int>& z,
                                                      double radius) {
  std::vector<double> sum(c.size()), count(c.size(), 1.0);
  for (int i = 0; i < c.size(); ++i) sum[i] = z[i];
  for (const auto& p : all_pairs(c))
    if (p.dx * p.dx + p.dy * p.dy < radius * radius) {
      sum[p.i] += z[p.j];
      sum[p.j] += z[p.i];
      count[p.i] += 1.0;
      count[p.j] += 1.0;
    }
  for (int i = 0; i < c.size(); ++i) sum[i] /= count[i];
  return sum;
}

}  // namespace rheo::oracles
