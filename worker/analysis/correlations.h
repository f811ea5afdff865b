#pragma once
// Velocity and spin correlations (docs/model.md "Observables"; docs/analysis.md).
//  - C_v(x) = <u_y,i u_y,j> over pairs in the same layer (|dy| < 1 small
//    diameter), binned by |dx| up to L/2, divided by C_v(0) = <u_y^2>.
//  - C_|omega|(x): the same with delta|omega|_i = |omega_i| - <|omega|>.
//  - C_omega(r): delta omega_i = omega_i - <omega>, all pairs binned by r up to
//    radial_max = 6 (contacts at r = 1.0, 1.2, 1.4 anti-correlate), divided by
//    <delta omega^2>.
// Errors of one configuration: the box is cut into `bands` horizontal bands; a
// pair belongs to the band of its first particle; the error is the standard
// deviation of the band estimates over sqrt(bands).
// Row and cell structures find the pairs (pair_search.h); the all-pairs
// oracles are in the test library (tests/oracles/reference_correlations.h).

#include <string>
#include <vector>

#include "worker/analysis/binned_function.h"
#include "worker/geometry/configuration.h"

namespace rheo::analysis {

struct CorrelationOptions {
  double layer_half_height = 1.0;  // same layer: |dy| below one small diameter
  double bin_width = 0.5;          // bins along x
  double radial_bin_width = 0.1;   // resolves the contact shells 1.0, 1.2, 1.4
  double radial_max = 6.0;         // C_omega(r) is short-ranged (a few shells); beyond, C_|omega|(x)
  int bands = 8;
};

// field[i] per particle; normalised by the mean of field^2.
BinnedFunction layer_correlation(const Configuration& c, const std::vector<double>& field,
                                 const CorrelationOptions& o = {});
BinnedFunction radial_correlation(const Configuration& c, const std::vector<double>& field,
                                  const CorrelationOptions& o = {});

struct Correlations {
  BinnedFunction c_v, c_absomega, c_omega;
};
// Needs uy and omega; throws std::invalid_argument naming what is missing.
Correlations compute_correlations(const Configuration& c, const CorrelationOptions& o = {});

// Length from the long-range decay C(x) ~ exp(-x/xi) (docs/analysis.md):
// a least-squares line through ln C(x) over the bins from x_min on, as long as
// C stays above `floor` and above twice its error, weighted by (err/C)^-2
// (unweighted if an error is zero), the slope error scaled up by
// sqrt(chi^2/dof) when that exceeds 1. xi = -1/slope, xi_err = slope_err *
// xi^2. Bins without pairs are skipped. The integral length is the
// trapezoid integral of C through (0, 1) and the bin centres up to the first
// non-positive value (for exp(-x/xi) it equals xi). box_bounded: C was still
// above the floor in the last bin (x near L/2), so xi is limited by the box.
struct DecayFitOptions {
  double x_min = 1.0;   // skip the first shell of neighbours
  double floor = 0.05;  // below this the decay is lost in noise
};
struct DecayFit {
  bool ok = false;
  std::string why;  // when !ok
  double xi = 0, xi_err = 0, integral = 0;
  double fit_from = 0, fit_to = 0;
  int fit_bins = 0;
  bool box_bounded = false;
};
DecayFit fit_exponential_decay(const BinnedFunction& c, const DecayFitOptions& o = {});

}  // namespace rheo::analysis
