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

// The bias law, |bias of sigma| / sigma <= kBiasCoefficient (dt / t_c)^kBiasOrder:
// the leading velocity-Verlet order, with the coefficient of the fit's
// 2-sigma upper bound at rate 1e-5, the rate where the bias is largest of
// those measured (docs/accuracy.md "dt at low rates": dt 0.4 biases sigma by
// +19.5 +- 7.5 % there, against +1.3 +- 1.8 % at rate 1e-2; the fit gives
// (1.08 +- 0.46) dt^2, so 2.006 dt^2 = 7.82 (dt / t_c)^2). At higher rates
// the rule is conservative.
inline constexpr double kBiasOrder = 2.0;
inline constexpr double kBiasCoefficient = 7.82;

// The systematic error allowed, as a fraction of the statistical one: a bias
// of a quarter of the standard error adds 3 % to the total error
// (sqrt(1 + 0.25^2) = 1.03).
inline constexpr double kBiasFraction = 0.25;

// Never past t_c / 10 (dt 0.2 at the default model: a margin of 3 below the
// end of the usable range at t_c / 3.3, docs/accuracy.md "The binary contact
// time"), never below t_c / 200 (dt 0.01, the smallest dt measured).
inline constexpr double kMaxOverTc = 0.1;
inline constexpr double kMinOverTc = 0.005;

// The dt "auto" gives a job: kBiasCoefficient (dt / t_c)^kBiasOrder =
// kBiasFraction * run.rel_error, clamped to [kMinOverTc, kMaxOverTc] t_c.
inline double auto_dt(const JobSpec& job) {
  const double x = std::pow(kBiasFraction * job.run.rel_error / kBiasCoefficient, 1.0 / kBiasOrder);
  return contact_time(job.model) * std::clamp(x, kMinOverTc, kMaxOverTc);
}

// The power balance's bound for a job whose dt the rule chose: the closure
// (docs/model.md "Power balance") may not exceed the bias allowed on sigma.
// The run halves dt when the closure is outside it by more than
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
