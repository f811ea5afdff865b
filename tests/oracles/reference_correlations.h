#pragma once
// The oracles of the pair-based microstructure estimators
// (worker/analysis/correlations.h, connectivity.h; docs/analysis.md): every
// pair i < j visited by a plain double loop with the textbook minimum image
// (floor and round, reference_forces.h), nothing shared with the analysis'
// cell grids, layer rows or accumulators. The fast estimators must agree to
// rounding (tests/unit/test_correlations.cpp, test_connectivity.cpp).
//  - layer correlation of a field f: pairs with |dy| < layer_half_height,
//    binned by |dx| in bins of bin_width up to L/2 (floor(L/2 / bin_width)
//    bins, at least one); value = <f_i f_j> over the bin's pairs / <f^2>;
//  - radial correlation: every pair with r < min(radial_max, L/2), binned by r
//    in bins of radial_bin_width;
//  - the error of a bin: the box cut into `bands` horizontal bands, a pair
//    belonging to the band of its first particle i, each band's estimate
//    (its pairs' mean of f_i f_j over its own <f^2>) taken where the band has
//    pairs in the bin, and the standard deviation of those over sqrt(count)
//    (none with fewer than two);
//  - coarse-grained contacts: q_i = mean of z over i and every j with
//    |r_ij| < radius.

#include <vector>

#include "worker/analysis/binned_function.h"
#include "worker/analysis/correlations.h"
#include "worker/geometry/configuration.h"

namespace rheo::oracles {

using analysis::BinnedFunction;
using analysis::CorrelationOptions;

BinnedFunction layer_correlation_reference(const Configuration& c, const std::vector<double>& f,
                                           const CorrelationOptions& o = {});
BinnedFunction radial_correlation_reference(const Configuration& c, const std::vector<double>& f,
                                            const CorrelationOptions& o = {});
std::vector<double> coarse_grained_contacts_reference(const Configuration& c, const std::vector<int>& z,
                                                      double radius);

}  // namespace rheo::oracles
