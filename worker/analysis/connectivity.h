#pragma once
// Coarse-grained connectivity (docs/model.md "Observables"): q_i is the mean of the
// contact numbers z_j over the particles j with |r_ij| < radius (3 small
// diameters), i itself included; P(q) is its histogram, normalised as a
// probability density (sum P dq = 1). Errors of one configuration from
// horizontal bands as in correlations.h. A cell grid finds the pairs; the
// all-pairs oracle is in the test library (tests/oracles/reference_correlations.h).

#include <vector>

#include "worker/analysis/binned_function.h"
#include "worker/analysis/contact_network.h"
#include "worker/geometry/configuration.h"

namespace rheo::analysis {

struct ConnectivityOptions {
  double radius = 3.0;
  double bin_width = 0.2;
  double q_max = 8.0;  // values at or above fall in the last bin
  int bands = 8;
};

std::vector<double> coarse_grained_contacts(const Configuration& c, const std::vector<int>& z,
                                            double radius);
BinnedFunction q_histogram(const Configuration& c, const std::vector<double>& q,
                           const ConnectivityOptions& o = {});

// The whole group: contact network -> z -> q -> P(q).
BinnedFunction connectivity_histogram(const Configuration& c, const ContactNetwork& net,
                                      const ConnectivityOptions& o = {});

}  // namespace rheo::analysis
