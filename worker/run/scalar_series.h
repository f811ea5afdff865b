#pragma once
// The sampled scalar series of one job: one row per sample, taken every
// job.run.sample_strain of strain (docs/model.md "Steady state and error"). Every
// quantity the four scalar groups need is recorded whenever the job samples
// at all (one measure() gives all of them, and the stopping rule needs sigma
// anyway), so which groups are reported is decided only at the end. The
// series are part of the runner's checkpoint.

#include <cstdint>
#include <vector>

#include "common/binary_io.h"
#include "common/job_spec.h"
#include "common/result.h"
#include "worker/engine/simulation.h"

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
  std::vector<double> sigma() const;  // -P_yx per sample

  void append(const engine::InstantSample& s, std::int64_t steps, double strain_now, double gamma_slide_now,
              int n_particles);
  void truncate(std::size_t n);  // keeps the first n samples
  void save(BlobWriter& w) const;
  void load(BlobReader& r);  // throws std::runtime_error on inconsistent lengths
};

// Fills r.observables with the estimates of the groups the job asked for
// (flow, contacts, dissipation, velocities; sigma always) over the steady
// part [start, size()). L is the box side. Ratios go through the delta method
// (docs/result.md); estimates that cannot be formed (too few samples, a zero
// denominator) are left out.
void estimate_observables(const ScalarSeries& s, std::size_t start, const JobSpec& job, double L, Result& r);

// The power-balance closure over [start, size()): (Gamma_total - Gamma_visc -
// Gamma_slide - Gamma_dashpot) / Gamma_total with its error (docs/model.md),
// the `closure` the dissipation group reports and what the dt rule watches
// (common/dt_rule.h). NaN when it cannot be formed (too few samples, rate 0).
Estimate closure_estimate(const ScalarSeries& s, std::size_t start, double gdot, double L);

}  // namespace rheo
