#pragma once
// The Verlet skin a job gets when it asks for numerics.skin = "auto" (the
// default). The skin trades listed pairs against rebuilds: per step the list
// costs about a + b s in pair visits (pairs per particle grow linearly with
// the skin s) and a rebuild every ~ s / (gdot dt (2 R_max + 2 s)) steps
// (NeighborList::needs_rebuild, the affine part), so for s << R_max the cost
// a + b s + c gdot dt / s is least at s* proportional to sqrt(gdot dt).
// The constant is measured (docs/performance.md "Verlet skin", bench_engine
// at phi 0.80, dt 0.05) and depends on whether the particle data stay in the
// core's cache: at N = 10000 the optimum sits near skin 0.02, 0.03 - 0.045,
// 0.1 - 0.15 and 0.3 - 0.5 for gdot = 1e-5, 1e-4, 1e-3, 1e-2, i.e.
// s* = 20 sqrt(gdot dt); at N = 1000 and 2500 (about 115 bytes per particle:
// inside the 1 MiB L2 of the benchmark machine) listed pairs are cheaper and the optimum at 1e-4 is
// 0.1 (45 sqrt(gdot dt)); at N = 5000 both constants run equally fast. The
// clamp keeps the skin above the non-affine jiggle of slow shear (and of
// gdot = 0) and below the range where pairs grow faster than linearly.

#include <algorithm>
#include <cmath>

#include "common/job_spec.h"

namespace rheo::engine {

inline constexpr double kAutoSkinMin = 0.02;
inline constexpr double kAutoSkinMax = 0.5;

inline constexpr int kAutoSkinSmallN = 4000;  // up to here the cache-resident constant

inline double auto_skin(double rate, double dt, int n) {
  const double k = n <= kAutoSkinSmallN ? 45.0 : 20.0;
  return std::clamp(k * std::sqrt(rate * dt), kAutoSkinMin, kAutoSkinMax);
}

// The skin a job's neighbour list is built with.
inline double verlet_skin(const JobSpec& job) {
  return job.numerics.skin ? *job.numerics.skin : auto_skin(job.rate, job.numerics.dt, job.n);
}

}  // namespace rheo::engine
