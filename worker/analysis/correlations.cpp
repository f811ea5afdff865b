#include "worker/analysis/correlations.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "worker/analysis/pair_search.h"
#include "worker/geometry/lees_edwards.h"

namespace rheo::analysis {

namespace {

// Per-band sums of f_i f_j by bin, and of f^2 per band for the normalisation.
class BandAccumulator {
 public:
  BandAccumulator(const Configuration& c, const std::vector<double>& f, int nbins, double width, int bands)
      : f_(f), nbins_(nbins), width_(width), inv_width_(1.0 / width), bands_(std::max(1, bands)), band_(c.size()),
        sum_(bands_ * nbins, 0.0), cnt_(bands_ * nbins, 0.0), self_(bands_, 0.0), nself_(bands_, 0.0) {
    if (static_cast<int>(f.size()) != c.size())
      throw std::invalid_argument("correlation: field has " + std::to_string(f.size()) + " values for " +
                                  std::to_string(c.size()) + " particles");
    const auto box = LeesEdwardsBox::of(c);
    for (int i = 0; i < c.size(); ++i) {
      double x = c.x[i], y = c.y[i];
      box.wrap(x, y);
      band_[i] = std::min(bands_ - 1, static_cast<int>(y / c.L * bands_));
      self_[band_[i]] += f[i] * f[i];
      nself_[band_[i]] += 1.0;
    }
  }
  void add(int i, int j, double distance) {
    const int bin = static_cast<int>(distance * inv_width_);
    if (bin >= nbins_) return;
    const int k = band_[i] * nbins_ + bin;
    sum_[k] += f_[i] * f_[j];
    cnt_[k] += 1.0;
  }
  BinnedFunction result() const {
    BinnedFunction out;
    out.bin_width = width_;
    double self = 0, nself = 0;
    for (int b = 0; b < bands_; ++b) self += self_[b], nself += nself_[b];
    const double c0 = nself > 0 ? self / nself : 0.0;
    for (int bin = 0; bin < nbins_; ++bin) {
      double s = 0, n = 0;
      std::vector<double> band_values;
      for (int b = 0; b < bands_; ++b) {
        const int k = b * nbins_ + bin;
        s += sum_[k];
        n += cnt_[k];
        if (cnt_[k] > 0 && self_[b] > 0) band_values.push_back((sum_[k] / cnt_[k]) / (self_[b] / nself_[b]));
      }
      out.x.push_back((bin + 0.5) * width_);
      out.count.push_back(n);
      out.value.push_back(n > 0 && c0 > 0 ? (s / n) / c0 : 0.0);
      double err = 0.0;
      const int m = static_cast<int>(band_values.size());
      if (m >= 2) {
        double mean = 0, var = 0;
        for (double v : band_values) mean += v / m;
        for (double v : band_values) var += (v - mean) * (v - mean) / (m - 1);
        err = std::sqrt(var / m);
      }
      out.err.push_back(err);
    }
    return out;
  }

 private:
  const std::vector<double>& f_;
  int nbins_;
  double width_, inv_width_;
  int bands_;
  std::vector<int> band_;
  std::vector<double> sum_, cnt_, self_, nself_;
};

int layer_bins(const Configuration& c, const CorrelationOptions& o) {
  return std::max(1, static_cast<int>(std::floor(0.5 * c.L / o.bin_width)));
}
double radial_range(const Configuration& c, const CorrelationOptions& o) {
  return std::min(o.radial_max, 0.5 * c.L);
}
int radial_bins(const Configuration& c, const CorrelationOptions& o) {
  return std::max(1, static_cast<int>(std::floor(radial_range(c, o) / o.radial_bin_width)));
}

std::vector<double> deviations(const std::vector<double>& v, bool absolute) {
  std::vector<double> d(v.size());
  double mean = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    d[i] = absolute ? std::abs(v[i]) : v[i];
    mean += d[i];
  }
  if (!v.empty()) mean /= static_cast<double>(v.size());
  for (double& x : d) x -= mean;
  return d;
}

// One pass over the layer pairs for several fields (C_v and C_|omega| share it).
template <class PairLoop>
std::vector<BinnedFunction> layer_pass(const Configuration& c, const std::vector<const std::vector<double>*>& fields,
                                       const CorrelationOptions& o, PairLoop&& loop) {
  std::vector<BandAccumulator> acc;
  acc.reserve(fields.size());
  for (const auto* f : fields) acc.emplace_back(c, *f, layer_bins(c, o), o.bin_width, o.bands);
  loop([&](int i, int j, double dx, double) {
    const double d = std::abs(dx);
    for (auto& a : acc) a.add(i, j, d);
  });
  std::vector<BinnedFunction> out;
  for (const auto& a : acc) out.push_back(a.result());
  return out;
}

std::vector<BinnedFunction> layer_correlations(const Configuration& c,
                                               const std::vector<const std::vector<double>*>& fields,
                                               const CorrelationOptions& o) {
  LayerRows rows(c, o.layer_half_height);
  return layer_pass(c, fields, o, [&](auto&& f) { rows.for_each_pair_in_layer(f); });
}

}  // namespace

BinnedFunction layer_correlation(const Configuration& c, const std::vector<double>& f,
                                 const CorrelationOptions& o) {
  return layer_correlations(c, {&f}, o)[0];
}

BinnedFunction radial_correlation(const Configuration& c, const std::vector<double>& f,
                                  const CorrelationOptions& o) {
  BandAccumulator acc(c, f, radial_bins(c, o), o.radial_bin_width, o.bands);
  CellGrid grid(c, radial_range(c, o));
  grid.for_each_pair_within(
      [&](int i, int j, double dx, double dy) { acc.add(i, j, std::sqrt(dx * dx + dy * dy)); });
  return acc.result();
}

Correlations compute_correlations(const Configuration& c, const CorrelationOptions& o) {
  if (static_cast<int>(c.uy.size()) != c.size())
    throw std::invalid_argument("correlations: configuration has no velocities (uy)");
  if (static_cast<int>(c.omega.size()) != c.size())
    throw std::invalid_argument("correlations: configuration has no spins (omega)");
  Correlations out;
  const std::vector<double> abs_omega = deviations(c.omega, true);
  auto layer = layer_correlations(c, {&c.uy, &abs_omega}, o);
  out.c_v = std::move(layer[0]);
  out.c_absomega = std::move(layer[1]);
  out.c_omega = radial_correlation(c, deviations(c.omega, false), o);
  return out;
}

DecayFit fit_exponential_decay(const BinnedFunction& c, const DecayFitOptions& o) {
  DecayFit fit;
  // Bins without pairs (a lattice has gaps between its distances) carry no
  // information: skip them.
  std::vector<int> bins;
  for (int k = 0; k < c.bins(); ++k)
    if (c.count.empty() || c.count[k] > 0) bins.push_back(k);
  const int nb = static_cast<int>(bins.size());
  // Integral length: trapezoids through (0, C(0) = 1) and the bin centres, up
  // to the first non-positive value.
  {
    double xp = 0.0, cp = 1.0;
    for (int b = 0; b < nb && c.value[bins[b]] > 0.0; ++b) {
      const int k = bins[b];
      fit.integral += 0.5 * (cp + c.value[k]) * (c.x[k] - xp);
      xp = c.x[k], cp = c.value[k];
    }
  }
  int first = 0;
  while (first < nb && c.x[bins[first]] < o.x_min) ++first;
  int last = first;  // one past the window
  while (last < nb && c.value[bins[last]] > o.floor && c.value[bins[last]] > 2.0 * c.err[bins[last]]) ++last;
  fit.fit_bins = last - first;
  fit.box_bounded = last == nb && fit.fit_bins > 0;
  if (fit.fit_bins < 3) {
    fit.why = "fewer than 3 bins above the noise floor from x = " + std::to_string(o.x_min);
    return fit;
  }
  fit.fit_from = c.x[bins[first]];
  fit.fit_to = c.x[bins[last - 1]];
  bool weighted = true;
  for (int b = first; b < last; ++b)
    if (!(c.err[bins[b]] > 0.0)) weighted = false;
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int b = first; b < last; ++b) {
    const int k = bins[b];
    const double y = std::log(c.value[k]);
    const double w = weighted ? std::pow(c.value[k] / c.err[k], 2) : 1.0;
    sw += w, sx += w * c.x[k], sy += w * y, sxx += w * c.x[k] * c.x[k], sxy += w * c.x[k] * y;
  }
  const double det = sw * sxx - sx * sx;
  const double slope = (sw * sxy - sx * sy) / det;
  const double icpt = (sy - slope * sx) / sw;
  double chi2 = 0;
  for (int b = first; b < last; ++b) {
    const int k = bins[b];
    const double r = std::log(c.value[k]) - (icpt + slope * c.x[k]);
    chi2 += (weighted ? std::pow(c.value[k] / c.err[k], 2) : 1.0) * r * r;
  }
  const int dof = fit.fit_bins - 2;
  double var_slope = sw / det;  // weighted: from the errors
  if (!weighted) var_slope *= dof > 0 ? chi2 / dof : 0.0;
  else if (dof > 0 && chi2 / dof > 1.0) var_slope *= chi2 / dof;  // Birge ratio
  if (!(slope < 0.0)) {
    fit.why = "ln C does not decrease over the fit window";
    return fit;
  }
  fit.ok = true;
  fit.xi = -1.0 / slope;
  fit.xi_err = std::sqrt(var_slope) * fit.xi * fit.xi;
  return fit;
}

}  // namespace rheo::analysis
