#pragma once
// A function sampled in bins (correlations, histograms): bin centres, values,
// errors, and how many pairs or particles fell in each bin. Plain data; the
// result's Function1D drops the counts.

#include <vector>

namespace rheo::analysis {

struct BinnedFunction {
  std::vector<double> x, value, err, count;
  double bin_width = 0.0;
  int bins() const { return static_cast<int>(x.size()); }
};

}  // namespace rheo::analysis
