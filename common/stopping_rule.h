#pragma once
// The floor of the stopping rule (docs/result.md "How a run ends"), in one
// place: the runner applies it, and the scheduler's cost model
// (scheduler/cost_model.h) predicts the strain it costs.
//
// Convergence requires this many effectively independent samples of sigma,
// and this many samples in the steady part. Checking the rule after every
// sample is optional stopping: on a short series blocking cannot see
// correlations longer than a few samples, reports n_eff ~ n, and a run stops
// on a lucky, too small stderr. With n_eff >= 20 alone, 1 seed in 16 stopped
// after strain 0.26 of measurement claiming 1.2 % and was 15 % off
// (tests/validation/test_error_calibration.cpp, docs/accuracy.md); the seeds
// that came out calibrated all had n_eff >= 115. 256 samples let blocking
// resolve correlations up to ~32 samples (strain 0.32 at the default
// sample_strain, the stress correlation strain measured at phi 0.78-0.80).

#include <cstddef>

namespace rheo::stopping {

constexpr double kMinNEff = 100.0;
constexpr std::size_t kMinSteadySamples = 256;

}  // namespace rheo::stopping
