#pragma once
// The Verlet skin a job gets when it asks for numerics.skin = "auto" (the
// default). The skin trades listed pairs against rebuilds: per step the list
// costs about a + b s in pair visits (pairs per particle grow linearly with
// the skin s) and a rebuild every ~ s / (gdot dt (2 R_max + 2 s)) steps
// (NeighborList::needs_rebuild, the affine part), so for s << R_max the cost
// a + b s + c gdot dt / s is least at s* proportional to sqrt(gdot dt).
// The constant is measured (docs/performance.md "Verlet skin"): bench_engine
// at phi 0.80, N = 2500 and 10000, gdot = 1e-5 ... 1e-2, dt = 0.05 put the
// optimum near 0.02, 0.03 - 0.05, 0.1 - 0.15 and 0.3 - 0.5, i.e.
// s* = 20 sqrt(gdot dt); the clamp keeps the skin above the non-affine
// jiggle of slow shear (and of gdot = 0) and below the range where pairs
// grow faster than linearly.

#include <algorithm>
#include <cmath>

#include "common/job_spec.h"

namespace rheo::engine {

inline constexpr double kAutoSkinMin = 0.02;
inline constexpr double kAutoSkinMax = 0.5;

inline double auto_skin(double rate, double dt) {
  return std::clamp(20.0 * std::sqrt(rate * dt), kAutoSkinMin, kAutoSkinMax);
}

// The skin a job's neighbour list is built with.
inline double verlet_skin(const JobSpec& job) {
  return job.numerics.skin ? *job.numerics.skin : auto_skin(job.rate, job.numerics.dt);
}

}  // namespace rheo::engine
