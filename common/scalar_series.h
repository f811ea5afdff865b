#pragma once
// The sampled scalar series of one job: one row per sample, taken every
// job.run.sample_strain of strain (docs/model.md "Steady state and error"). Every
// quantity the four scalar groups need is recorded whenever the job samples
// at all (one measure() gives all of them, and the stopping rule needs sigma
// anyway), so which groups are reported is decided only at the end. The
// series are part of the runner's checkpoint.

// Plain data (no engine, no JSON), so that the checkpoint format that holds
// it (common/runner_checkpoint.h) can be read by the scheduler too; the
// runner fills it (append_sample, worker/run/series_estimates.h).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/binary_io.h"

namespace rheo {

struct ScalarSeries {
  std::vector<std::int64_t> step;  // shear steps done at the sample
  std::vector<double> strain;      // accumulated strain at the sample
  std::vector<double> pxx, pxy, pyx, pyy;
  std::vector<double> n_contacts, n_sliding, n_rattlers, z_nr;
  std::vector<double> gamma_visc, gamma_dashpot;
  // Mean slide dissipation rate over the interval that ends at the sample:
  // the difference of engine.slide_energy() over the interval / its duration.
  std::vector<double> gamma_slide;
  std::vector<double> u2;         // <|u_i|^2> over particles
  std::vector<double> var_omega;  // <(omega_i - <omega>)^2> over particles

  std::size_t size() const { return step.size(); }
  std::vector<double> sigma() const;     // -P_yx per sample
  std::vector<double> pressure() const;  // (P_xx + P_yy) / 2 per sample

  void truncate(std::size_t n);  // keeps the first n samples
  void save(BlobWriter& w) const;
  void load(BlobReader& r);  // throws std::runtime_error on inconsistent lengths
};

}  // namespace rheo
