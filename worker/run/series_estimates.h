#pragma once
// What the runner does with its sampled series (common/scalar_series.h): a
// new row from one engine measurement, and the estimates of the steady part
// that the result reports.

#include <cstddef>
#include <cstdint>

#include "common/job_spec.h"
#include "common/result.h"
#include "common/scalar_series.h"
#include "worker/engine/simulation.h"

namespace rheo {

// Appends one sample: the engine's measurement at `steps`, the strain then,
// the slide dissipation rate over the interval that ends here.
void append_sample(ScalarSeries& s, const engine::InstantSample& m, std::int64_t steps, double strain_now,
                   double gamma_slide_now, int n_particles);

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
