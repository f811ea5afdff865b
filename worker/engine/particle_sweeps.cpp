#include "worker/engine/particle_sweeps.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "worker/engine/contact_law.h"
#include "worker/engine/pair_kernel.h"

namespace rheo::engine {

// Scalar on purpose: vectorised with SSE2 selects for the wrap it measured
// 6 % slower than these well-predicted branches (docs/performance.md); the
// AVX2 and AVX-512 sweeps do the same operations four and eight particles
// at a time.
template <bool Spin>
double kick_drift_scalar(const KickDriftArgs& a, int i0, int i1) {
  double* __restrict x = a.x;
  double* __restrict y = a.y;
  double* __restrict ux = a.ux;
  double* __restrict uy = a.uy;
  double* __restrict w = a.w;
  double* __restrict Dx = a.Dx;
  double* __restrict Dy = a.Dy;
  const double h = a.h, dt = a.dt, gdot = a.gdot;
  double max_d2 = 0.0;
  for (int i = i0; i < i1; ++i) {
    ux[i] += h * a.fx[i] * a.im[i];
    uy[i] += h * a.fy[i] * a.im[i];
    if constexpr (Spin) w[i] += h * a.tq[i] * a.iI[i];
    const double ddx = ux[i] * dt, ddy = uy[i] * dt;
    x[i] += ddx + gdot * (y[i] + 0.5 * ddy) * dt;
    y[i] += ddy;
    Dx[i] += ddx;
    Dy[i] += ddy;
    max_d2 = std::max(max_d2, Dx[i] * Dx[i] + Dy[i] * Dy[i]);
    wrap_into_box(a.box, x[i], y[i]);
  }
  return max_d2;
}

template double kick_drift_scalar<true>(const KickDriftArgs&, int, int);
template double kick_drift_scalar<false>(const KickDriftArgs&, int, int);

template <bool Spin>
void close_kick_scalar(const CloseKickArgs& a, int i0, int i1) {
  double* __restrict fx = a.fx;
  double* __restrict fy = a.fy;
  double* __restrict ux = a.ux;
  double* __restrict uy = a.uy;
  double* __restrict w = a.w;
  const double zeta = a.zeta, gdot = a.gdot, h = a.h;
#pragma omp simd
  for (int i = i0; i < i1; ++i) {
    fx[i] += -zeta * ux[i] - a.m[i] * gdot * uy[i];
    fy[i] += -zeta * uy[i];
    ux[i] += h * fx[i] * a.im[i];
    uy[i] += h * fy[i] * a.im[i];
    if constexpr (Spin) w[i] += h * a.tq[i] * a.iI[i];
  }
}

template void close_kick_scalar<true>(const CloseKickArgs&, int, int);
template void close_kick_scalar<false>(const CloseKickArgs&, int, int);

CloseKick close_kick_for(SimdPath path, bool spin) {
  if (path == SimdPath::avx512)
    if (CloseKick k = close_kick_avx512(spin)) return k;
  if (path == SimdPath::avx2)
    if (CloseKick k = close_kick_avx2(spin)) return k;
  return spin ? close_kick_scalar<true> : close_kick_scalar<false>;
}

namespace {

static_assert(kPairForceStride == 4, "the gathers read records of (F_x, F_y, F_t, 0)");

// F_x and F_y of a record as one 2-double vector (SSE2 on any x86-64), F_t
// apart: the vector version of pair_gather.inc compiled for SSE2 (each
// 4-double operation as two) measured 4 - 13 % slower in total at
// N = 2500. The same operations per lane as pair_gather.inc, so the same
// bits.
template <bool Friction>
void gather_pair_forces_portable(const PairGatherArgs& a, int i0, int i1) {
  typedef double v2 __attribute__((vector_size(16)));
  const std::int32_t* __restrict start = a.start;
  const std::int32_t* __restrict rs = a.rev_start;
  const std::int32_t* __restrict rp = a.rev_pair;
  const double* __restrict f = a.f;
  for (int i = i0; i < i1; ++i) {
    const double R = a.R[i];
    v2 g = {0.0, 0.0}, o = {0.0, 0.0};
    double gt = 0.0, ot = 0.0;
    for (int q = rs[i]; q < rs[i + 1]; ++q) {
      const double* r = f + kPairForceStride * rp[q];
      v2 xy;
      std::memcpy(&xy, r, sizeof xy);
      g = g - xy;
      if constexpr (Friction) gt += contact_torque(R, r[2]);
    }
    for (int k = start[i]; k < start[i + 1]; ++k) {
      const double* r = f + kPairForceStride * k;
      v2 xy;
      std::memcpy(&xy, r, sizeof xy);
      o = o + xy;
      if constexpr (Friction) ot += contact_torque(R, r[2]);
    }
    const v2 t = g + o;
    a.fx[i] = t[0];
    a.fy[i] = t[1];
    if constexpr (Friction) a.tq[i] = gt + ot;
  }
}

}  // namespace

PairGather gather_for(SimdPath path, bool friction) {
  if (path == SimdPath::avx512 || path == SimdPath::avx2)
    if (PairGather g = gather_avx2(friction)) return g;  // 4 doubles per record: AVX-512 adds nothing
  return friction ? gather_pair_forces_portable<true> : gather_pair_forces_portable<false>;
}

namespace {
template <bool Spin>
double close_kick_drift_scalar(const CloseKickArgs& c, const KickDriftArgs& a, int i0, int i1) {
  close_kick_scalar<Spin>(c, i0, i1);
  return kick_drift_scalar<Spin>(a, i0, i1);
}
}  // namespace

CloseKickDrift close_kick_drift_for(SimdPath path, bool spin) {
  if (path == SimdPath::avx512)
    if (CloseKickDrift k = close_kick_drift_avx512(spin)) return k;
  if (path == SimdPath::avx2)
    if (CloseKickDrift k = close_kick_drift_avx2(spin)) return k;
  return spin ? close_kick_drift_scalar<true> : close_kick_drift_scalar<false>;
}

KickDrift kick_drift_for(SimdPath path, bool spin) {
  if (path == SimdPath::avx512)
    if (KickDrift k = kick_drift_avx512(spin)) return k;
  if (path == SimdPath::avx2)
    if (KickDrift k = kick_drift_avx2(spin)) return k;
  return spin ? kick_drift_scalar<true> : kick_drift_scalar<false>;
}

}  // namespace rheo::engine
