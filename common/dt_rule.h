#pragma once
// The dt rule: `numerics.dt: "auto"` (docs/job.md) picks the largest timestep
// whose systematic error on sigma stays below a fixed fraction of the job's
// own error target, from the bias law measured in docs/accuracy.md ("dt at
// low rates"). The choice is made once, when the spec is read, and
// stored as a number (a stored job keeps its dt); the run then watches the
// power balance and halves dt when it leaves its bound (closure_bound below,
// worker/run/job_runner.cpp).
//
// Everything is in units of the binary contact time t_c of two small disks,
// so that a job with another k_n or gamma_n gets the same dt / t_c.

#include <algorithm>
#include <cmath>
#include <iterator>

#include "common/job_spec.h"

namespace rheo::dt_rule {

// The binary contact time of two small disks (R = 1/2, areal density 1, so
// m = pi/4 and m_eff = pi/8) for the linear spring-dashpot of docs/model.md:
// t_c = pi / sqrt(k_n / m_eff - (gamma_n / (2 m_eff))^2); for an overdamped
// pair (no oscillation) the undamped half period pi / sqrt(k_n / m_eff).
inline double contact_time(const ModelParams& m) {
  const double m_eff = M_PI / 8.0;
  const double w0 = m.kn / m_eff, d = m.gamma_n / (2.0 * m_eff);
  const double w2 = w0 - d * d;
  return M_PI / std::sqrt(w2 > 0.0 ? w2 : w0);
}

// The bias law, |bias of sigma| / sigma <= B (dt / t_c)^kBiasOrder, the
// leading velocity-Verlet order, with B the 2-sigma upper bound of the fit at
// each rate measured (docs/accuracy.md "dt at low rates", phi 0.80, N 256,
// dt 0.025 to 0.4): the bias grows as the rate falls, and dt 0.4 that is
// unbiased to 1 % at rate 1e-3 biases sigma by +19.5 +- 7.5 % at 1e-5.
inline constexpr double kBiasOrder = 2.0;
struct BiasBound {
  double rate;  // measured at this rate; used for jobs at this rate and up to the next one measured
  double B;     // (|a| + 2 sigma_a) t_c^2, a from bias / sigma = a dt^2
};
// Highest rate first. 1e-3: a = -0.032 +- 0.061 (8 seeds); 1e-4: 0.013 +-
// 0.065 (32 seeds); 1e-5: 1.08 +- 0.46; 1e-6 (six seeds, each run too short
// for its own error bar, so sigma_a from the scatter of the per-seed
// differences): -0.85 +- 0.69, which resolves nothing but bounds less
// tightly than 1e-5 (t_c^2 = 3.90). Rate 1e-2 (N 100) bounds a below 0.14,
// within the 1e-3 entry.
inline constexpr BiasBound kBiasBounds[] = {{1e-3, 0.598}, {1e-4, 0.556}, {1e-5, 7.82}, {1e-6, 8.65}};

// The bound for a job's rate: the largest of those measured at the highest
// measured rate not above it and at every higher rate (the bias does not
// shrink as the rate falls: the 1e-4 runs bound it more tightly than the
// 1e-3 runs did, which says nothing smaller is true at 1e-4), and the lowest
// rate's below it. A job between two measured rates gets the lower rate's.
inline double bias_coefficient(double rate) {
  double B = 0.0;
  for (const BiasBound& b : kBiasBounds) {
    B = std::max(B, b.B);
    if (rate >= b.rate) return B;
  }
  return B;
}

// The systematic error allowed, as a fraction of the statistical one: a bias
// of a quarter of the standard error adds 3 % to the total error
// (sqrt(1 + 0.25^2) = 1.03).
inline constexpr double kBiasFraction = 0.25;

// Never past t_c / 10 (dt 0.2 at the default model: a margin of 3 below the
// end of the usable range at t_c / 3.3, docs/accuracy.md "The binary contact
// time"), never below t_c / 200 (dt 0.01, the smallest dt measured).
inline constexpr double kMaxOverTc = 0.1;
inline constexpr double kMinOverTc = 0.005;

// The dt "auto" gives a job: bias_coefficient(rate) (dt / t_c)^kBiasOrder =
// kBiasFraction * run.rel_error, clamped to [kMinOverTc, kMaxOverTc] t_c.
inline double auto_dt(const JobSpec& job) {
  const double x = std::pow(kBiasFraction * job.run.rel_error / bias_coefficient(job.rate), 1.0 / kBiasOrder);
  return contact_time(job.model) * std::clamp(x, kMinOverTc, kMaxOverTc);
}

// The law's bound on |bias of sigma| / sigma at any dt: what a result at
// that dt may carry, whether "auto" chose it or not. Where several runs are
// pooled (scheduler/report_replicas.h) the pooled error can fall below the
// bias the rule allowed each run (a quarter of each run's own target), so
// the report sets the two side by side.
inline double bias_bound(double rate, double dt, const ModelParams& m) {
  const double x = dt / contact_time(m);
  return bias_coefficient(rate) * std::pow(x, kBiasOrder);
}

// The power balance's bound for a job whose dt the rule chose: the closure
// (docs/model.md "Power balance") may not exceed the bias allowed on sigma.
// The run halves dt when the engine's energy audit (with the stored energy's
// change) is outside it and the sampled closure is outside it by more than
// kClosureSigmas of its standard errors. This guards against gross
// integration errors (at rate 1e-2 the closure grows as dt^1.5 and is
// resolved to 0.003 in a short run); at rate 1e-5 and N = 256 its own error
// is 0.03-0.05 per run, and the +20 % bias of sigma at dt 0.4 there leaves
// it closed, so the law above, not the guard, keeps low-rate jobs right.
inline double closure_bound(const JobSpec& job) { return kBiasFraction * job.run.rel_error; }
inline constexpr double kClosureSigmas = 2.0;

// How often the run may halve dt (dt / 16 at most): a closure that stays
// open past that is no timestep error, and the run goes on with a note.
inline constexpr int kMaxHalvings = 4;

}  // namespace rheo::dt_rule
