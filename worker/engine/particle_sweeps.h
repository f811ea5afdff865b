#pragma once
// The step's per-particle sweeps (integrator.h):
//  - the first (steps 1-2) for particles [i0, i1): half kick with the stored
//    force, drift, Lees-Edwards wrap, displacement bookkeeping; returns their
//    max |D|^2;
//  - the closing one (step 5): drag and shear term added to the contact
//    forces, then the second half kick;
//  - the two fused, the closing one of a step then the first of the next;
//  - the gather of the pair forces (pass 2 of forces.h), before the closing
//    one.
// One portable version of each and, on x86-64, AVX2 and AVX-512 ones
// (particle_sweeps_x86.cpp) doing the same operations in the same order per
// particle (the wrap as selects with the same comparisons), so all give the
// same bits; the path follows the pair kernel's (Execution::simd).

#include <cstdint>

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
KickDrift kick_drift_avx2(bool spin);
KickDrift kick_drift_avx512(bool spin);

// The step's closing sweep (integrator.h, step 5) for particles [i0, i1):
// adds drag and the shear term -m gdot u_y x_hat to the contact forces, then
// kicks by h. Same paths and same-bits promise as the first sweep.
struct CloseKickArgs {
  double* fx;
  double* fy;
  double* ux;
  double* uy;
  double* w;
  const double* tq;
  const double* m;
  const double* im;
  const double* iI;
  double zeta = 0.0;
  double gdot = 0.0;
  double h = 0.0;
};
using CloseKick = void (*)(const CloseKickArgs&, int i0, int i1);
CloseKick close_kick_for(SimdPath path, bool spin);
template <bool Spin>
void close_kick_scalar(const CloseKickArgs& a, int i0, int i1);
CloseKick close_kick_avx2(bool spin);
CloseKick close_kick_avx512(bool spin);

// The closing sweep of a step and the first sweep of the next, fused per
// particle (close_kick, then kick_drift); returns kick_drift's max |D|^2.
// Both argument sets must point at the same particle arrays (the vector
// versions read each array through one of them only).
using CloseKickDrift = double (*)(const CloseKickArgs&, const KickDriftArgs&, int i0, int i1);
CloseKickDrift close_kick_drift_for(SimdPath path, bool spin);
CloseKickDrift close_kick_drift_avx2(bool spin);
CloseKickDrift close_kick_drift_avx512(bool spin);

// Pass 2 of the contact forces (forces.h) for particles [i0, i1): each
// particle's total contact force and (Friction) torque from the pair-force
// records (pair_kernel.h), assigned to fx, fy, tq: first the pairs that list
// it as partner (ascending pair index) with the minus sign, then its own
// pairs (ascending), summed apart and added at the end. The torque of every
// pair is -R_i F_t. A portable version and an AVX2 one (pair_gather.inc,
// also taken by the AVX-512 path); both give the same bits.
// f holds kPairForceStride = 4 doubles per pair (pair_kernel.h).
struct PairGatherArgs {
  const std::int32_t* start;      // the list's CSR offsets of own pairs
  const std::int32_t* rev_start;  // CSR offsets of the pairs listing i as partner
  const std::int32_t* rev_pair;   // those pairs
  const double* R;
  const double* f;  // the pair-force records
  double* fx;
  double* fy;
  double* tq;
};
using PairGather = void (*)(const PairGatherArgs&, int i0, int i1);
PairGather gather_for(SimdPath path, bool friction);
PairGather gather_avx2(bool friction);  // nullptr off x86-64

}  // namespace rheo::engine
