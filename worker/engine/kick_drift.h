#pragma once
// The step's first sweep (integrator.h, steps 1-2) for particles [i0, i1):
// half kick with the stored force, drift, Lees-Edwards wrap, displacement
// bookkeeping. Returns their max |D|^2. One portable version and, on x86-64,
// an AVX-512 one (kick_drift_x86.cpp) that does the same operations in the
// same order per particle (the wrap as selects with the same comparisons),
// so both give the same bits; the path follows the pair kernel's
// (Execution::simd).

#include "worker/engine/simd_path.h"
#include "worker/geometry/lees_edwards.h"

namespace rheo::engine {

struct KickDriftArgs {
  double* x;
  double* y;
  double* ux;
  double* uy;
  double* w;
  double* Dx;
  double* Dy;
  const double* fx;
  const double* fy;
  const double* tq;
  const double* im;
  const double* iI;
  LeesEdwardsBox box;
  double h = 0.0;     // dt / 2
  double dt = 0.0;
  double gdot = 0.0;
};

using KickDrift = double (*)(const KickDriftArgs&, int i0, int i1);

// The sweep of a path; Spin: spins move (friction).
KickDrift kick_drift_for(SimdPath path, bool spin);

template <bool Spin>
double kick_drift_scalar(const KickDriftArgs& a, int i0, int i1);

// nullptr off x86-64.
KickDrift kick_drift_avx512(bool spin);

}  // namespace rheo::engine
