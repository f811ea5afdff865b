// The AVX2 and AVX-512 particle sweeps (particle_sweeps.h). Compiled for any
// x86-64 target: only these functions carry the wider instruction sets (GCC
// target pragmas), and they are called only when the CPU has them
// (simd_path.cpp). Per lane the
// operations of kick_drift_scalar and close_kick_scalar, in the same order
// (no FMA: -ffp-contract=off); the wrap of lees_edwards.h as selects with
// the same comparisons, and the max as (m < d2 ? d2 : m), as std::max; the
// remainders through the scalar sweeps. Nothing from a shared header is
// instantiated inside the target region.
#include "worker/engine/particle_sweeps.h"

#if defined(__x86_64__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

namespace rheo::engine {

#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2_impl {

// blendv(a, b, m): m ? b : a, lane by lane (all-ones lanes of m).
template <bool Spin>
double kick_drift_vec(const KickDriftArgs& a, int i0, int i1) {
  const __m256d h = _mm256_set1_pd(a.h), dt = _mm256_set1_pd(a.dt), gdot = _mm256_set1_pd(a.gdot);
  const __m256d half = _mm256_set1_pd(0.5), L = _mm256_set1_pd(a.box.L), off = _mm256_set1_pd(a.box.offset);
  const __m256d zero = _mm256_setzero_pd();
  __m256d mx = zero;
  int i = i0;
  for (; i + 4 <= i1; i += 4) {
    __m256d ux = _mm256_add_pd(_mm256_loadu_pd(a.ux + i),
                               _mm256_mul_pd(_mm256_mul_pd(h, _mm256_loadu_pd(a.fx + i)), _mm256_loadu_pd(a.im + i)));
    __m256d uy = _mm256_add_pd(_mm256_loadu_pd(a.uy + i),
                               _mm256_mul_pd(_mm256_mul_pd(h, _mm256_loadu_pd(a.fy + i)), _mm256_loadu_pd(a.im + i)));
    _mm256_storeu_pd(a.ux + i, ux);
    _mm256_storeu_pd(a.uy + i, uy);
    if constexpr (Spin)
      _mm256_storeu_pd(a.w + i, _mm256_add_pd(_mm256_loadu_pd(a.w + i),
                                              _mm256_mul_pd(_mm256_mul_pd(h, _mm256_loadu_pd(a.tq + i)),
                                                            _mm256_loadu_pd(a.iI + i))));
    const __m256d ddx = _mm256_mul_pd(ux, dt), ddy = _mm256_mul_pd(uy, dt);
    __m256d y = _mm256_loadu_pd(a.y + i);
    __m256d x = _mm256_add_pd(
        _mm256_loadu_pd(a.x + i),
        _mm256_add_pd(ddx, _mm256_mul_pd(_mm256_mul_pd(gdot, _mm256_add_pd(y, _mm256_mul_pd(half, ddy))), dt)));
    y = _mm256_add_pd(y, ddy);
    const __m256d Dx = _mm256_add_pd(_mm256_loadu_pd(a.Dx + i), ddx);
    const __m256d Dy = _mm256_add_pd(_mm256_loadu_pd(a.Dy + i), ddy);
    _mm256_storeu_pd(a.Dx + i, Dx);
    _mm256_storeu_pd(a.Dy + i, Dy);
    const __m256d d2 = _mm256_add_pd(_mm256_mul_pd(Dx, Dx), _mm256_mul_pd(Dy, Dy));
    mx = _mm256_blendv_pd(mx, d2, _mm256_cmp_pd(mx, d2, _CMP_LT_OQ));
    // wrap_into_box: y first (with the offset), then x; the AVX-512 sweep's
    // masked operations as blends.
    const __m256d top = _mm256_cmp_pd(y, L, _CMP_GE_OQ);
    const __m256d bot = _mm256_andnot_pd(top, _mm256_cmp_pd(y, zero, _CMP_LT_OQ));
    y = _mm256_blendv_pd(y, _mm256_sub_pd(y, L), top);
    x = _mm256_blendv_pd(x, _mm256_sub_pd(x, off), top);
    y = _mm256_blendv_pd(y, _mm256_add_pd(y, L), bot);
    x = _mm256_blendv_pd(x, _mm256_add_pd(x, off), bot);
    y = _mm256_blendv_pd(y, zero, _mm256_and_pd(bot, _mm256_cmp_pd(y, L, _CMP_GE_OQ)));
    const __m256d right = _mm256_cmp_pd(x, L, _CMP_GE_OQ);
    const __m256d left = _mm256_andnot_pd(right, _mm256_cmp_pd(x, zero, _CMP_LT_OQ));
    x = _mm256_blendv_pd(x, _mm256_sub_pd(x, L), right);
    x = _mm256_blendv_pd(x, _mm256_sub_pd(x, L), _mm256_and_pd(right, _mm256_cmp_pd(x, L, _CMP_GE_OQ)));
    x = _mm256_blendv_pd(x, _mm256_add_pd(x, L), left);
    x = _mm256_blendv_pd(x, _mm256_add_pd(x, L), _mm256_and_pd(left, _mm256_cmp_pd(x, zero, _CMP_LT_OQ)));
    x = _mm256_blendv_pd(x, zero, _mm256_and_pd(left, _mm256_cmp_pd(x, L, _CMP_GE_OQ)));
    _mm256_storeu_pd(a.x + i, x);
    _mm256_storeu_pd(a.y + i, y);
  }
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, mx);
  double max_d2 = 0.0;
  for (double v : lanes) max_d2 = max_d2 < v ? v : max_d2;
  const double rest = kick_drift_scalar<Spin>(a, i, i1);
  return max_d2 < rest ? rest : max_d2;
}

template <bool Spin>
void close_kick_vec(const CloseKickArgs& a, int i0, int i1) {
  const __m256d mzeta = _mm256_set1_pd(-a.zeta), gdot = _mm256_set1_pd(a.gdot), h = _mm256_set1_pd(a.h);
  int i = i0;
  for (; i + 4 <= i1; i += 4) {
    const __m256d ux = _mm256_loadu_pd(a.ux + i), uy = _mm256_loadu_pd(a.uy + i), im = _mm256_loadu_pd(a.im + i);
    const __m256d fx = _mm256_add_pd(
        _mm256_loadu_pd(a.fx + i),
        _mm256_sub_pd(_mm256_mul_pd(mzeta, ux), _mm256_mul_pd(_mm256_mul_pd(_mm256_loadu_pd(a.m + i), gdot), uy)));
    const __m256d fy = _mm256_add_pd(_mm256_loadu_pd(a.fy + i), _mm256_mul_pd(mzeta, uy));
    _mm256_storeu_pd(a.fx + i, fx);
    _mm256_storeu_pd(a.fy + i, fy);
    _mm256_storeu_pd(a.ux + i, _mm256_add_pd(ux, _mm256_mul_pd(_mm256_mul_pd(h, fx), im)));
    _mm256_storeu_pd(a.uy + i, _mm256_add_pd(uy, _mm256_mul_pd(_mm256_mul_pd(h, fy), im)));
    if constexpr (Spin)
      _mm256_storeu_pd(a.w + i, _mm256_add_pd(_mm256_loadu_pd(a.w + i),
                                              _mm256_mul_pd(_mm256_mul_pd(h, _mm256_loadu_pd(a.tq + i)),
                                                            _mm256_loadu_pd(a.iI + i))));
  }
  close_kick_scalar<Spin>(a, i, i1);
}

}  // namespace avx2_impl
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f")
namespace avx512_impl {

template <bool Spin>
double kick_drift_vec(const KickDriftArgs& a, int i0, int i1) {
  const __m512d h = _mm512_set1_pd(a.h), dt = _mm512_set1_pd(a.dt), gdot = _mm512_set1_pd(a.gdot);
  const __m512d half = _mm512_set1_pd(0.5), L = _mm512_set1_pd(a.box.L), off = _mm512_set1_pd(a.box.offset);
  const __m512d zero = _mm512_setzero_pd();
  __m512d mx = zero;
  int i = i0;
  for (; i + 8 <= i1; i += 8) {
    __m512d ux = _mm512_add_pd(_mm512_loadu_pd(a.ux + i),
                               _mm512_mul_pd(_mm512_mul_pd(h, _mm512_loadu_pd(a.fx + i)), _mm512_loadu_pd(a.im + i)));
    __m512d uy = _mm512_add_pd(_mm512_loadu_pd(a.uy + i),
                               _mm512_mul_pd(_mm512_mul_pd(h, _mm512_loadu_pd(a.fy + i)), _mm512_loadu_pd(a.im + i)));
    _mm512_storeu_pd(a.ux + i, ux);
    _mm512_storeu_pd(a.uy + i, uy);
    if constexpr (Spin)
      _mm512_storeu_pd(a.w + i, _mm512_add_pd(_mm512_loadu_pd(a.w + i),
                                              _mm512_mul_pd(_mm512_mul_pd(h, _mm512_loadu_pd(a.tq + i)),
                                                            _mm512_loadu_pd(a.iI + i))));
    const __m512d ddx = _mm512_mul_pd(ux, dt), ddy = _mm512_mul_pd(uy, dt);
    __m512d y = _mm512_loadu_pd(a.y + i);
    __m512d x = _mm512_add_pd(
        _mm512_loadu_pd(a.x + i),
        _mm512_add_pd(ddx, _mm512_mul_pd(_mm512_mul_pd(gdot, _mm512_add_pd(y, _mm512_mul_pd(half, ddy))), dt)));
    y = _mm512_add_pd(y, ddy);
    const __m512d Dx = _mm512_add_pd(_mm512_loadu_pd(a.Dx + i), ddx);
    const __m512d Dy = _mm512_add_pd(_mm512_loadu_pd(a.Dy + i), ddy);
    _mm512_storeu_pd(a.Dx + i, Dx);
    _mm512_storeu_pd(a.Dy + i, Dy);
    const __m512d d2 = _mm512_add_pd(_mm512_mul_pd(Dx, Dx), _mm512_mul_pd(Dy, Dy));
    mx = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(mx, d2, _CMP_LT_OQ), mx, d2);
    // wrap_into_box: y first (with the offset), then x.
    const __mmask8 top = _mm512_cmp_pd_mask(y, L, _CMP_GE_OQ);
    const __mmask8 bot = static_cast<__mmask8>(~top & _mm512_cmp_pd_mask(y, zero, _CMP_LT_OQ));
    y = _mm512_mask_sub_pd(y, top, y, L);
    x = _mm512_mask_sub_pd(x, top, x, off);
    y = _mm512_mask_add_pd(y, bot, y, L);
    x = _mm512_mask_add_pd(x, bot, x, off);
    y = _mm512_mask_mov_pd(y, static_cast<__mmask8>(bot & _mm512_cmp_pd_mask(y, L, _CMP_GE_OQ)), zero);
    const __mmask8 right = _mm512_cmp_pd_mask(x, L, _CMP_GE_OQ);
    const __mmask8 left = static_cast<__mmask8>(~right & _mm512_cmp_pd_mask(x, zero, _CMP_LT_OQ));
    x = _mm512_mask_sub_pd(x, right, x, L);
    x = _mm512_mask_sub_pd(x, static_cast<__mmask8>(right & _mm512_cmp_pd_mask(x, L, _CMP_GE_OQ)), x, L);
    x = _mm512_mask_add_pd(x, left, x, L);
    x = _mm512_mask_add_pd(x, static_cast<__mmask8>(left & _mm512_cmp_pd_mask(x, zero, _CMP_LT_OQ)), x, L);
    x = _mm512_mask_mov_pd(x, static_cast<__mmask8>(left & _mm512_cmp_pd_mask(x, L, _CMP_GE_OQ)), zero);
    _mm512_storeu_pd(a.x + i, x);
    _mm512_storeu_pd(a.y + i, y);
  }
  alignas(64) double lanes[8];
  _mm512_store_pd(lanes, mx);
  double max_d2 = 0.0;
  for (double v : lanes) max_d2 = max_d2 < v ? v : max_d2;
  const double rest = kick_drift_scalar<Spin>(a, i, i1);
  return max_d2 < rest ? rest : max_d2;
}

template <bool Spin>
void close_kick_vec(const CloseKickArgs& a, int i0, int i1) {
  const __m512d mzeta = _mm512_set1_pd(-a.zeta), gdot = _mm512_set1_pd(a.gdot), h = _mm512_set1_pd(a.h);
  int i = i0;
  for (; i + 8 <= i1; i += 8) {
    const __m512d ux = _mm512_loadu_pd(a.ux + i), uy = _mm512_loadu_pd(a.uy + i), im = _mm512_loadu_pd(a.im + i);
    // fx += -zeta ux - m gdot uy; fy += -zeta uy (the scalar sweep's order).
    const __m512d fx = _mm512_add_pd(
        _mm512_loadu_pd(a.fx + i),
        _mm512_sub_pd(_mm512_mul_pd(mzeta, ux), _mm512_mul_pd(_mm512_mul_pd(_mm512_loadu_pd(a.m + i), gdot), uy)));
    const __m512d fy = _mm512_add_pd(_mm512_loadu_pd(a.fy + i), _mm512_mul_pd(mzeta, uy));
    _mm512_storeu_pd(a.fx + i, fx);
    _mm512_storeu_pd(a.fy + i, fy);
    _mm512_storeu_pd(a.ux + i, _mm512_add_pd(ux, _mm512_mul_pd(_mm512_mul_pd(h, fx), im)));
    _mm512_storeu_pd(a.uy + i, _mm512_add_pd(uy, _mm512_mul_pd(_mm512_mul_pd(h, fy), im)));
    if constexpr (Spin)
      _mm512_storeu_pd(a.w + i, _mm512_add_pd(_mm512_loadu_pd(a.w + i),
                                              _mm512_mul_pd(_mm512_mul_pd(h, _mm512_loadu_pd(a.tq + i)),
                                                            _mm512_loadu_pd(a.iI + i))));
  }
  close_kick_scalar<Spin>(a, i, i1);
}

}  // namespace avx512_impl
#pragma GCC pop_options

KickDrift kick_drift_avx2(bool spin) {
  return spin ? avx2_impl::kick_drift_vec<true> : avx2_impl::kick_drift_vec<false>;
}
CloseKick close_kick_avx2(bool spin) {
  return spin ? avx2_impl::close_kick_vec<true> : avx2_impl::close_kick_vec<false>;
}
KickDrift kick_drift_avx512(bool spin) {
  return spin ? avx512_impl::kick_drift_vec<true> : avx512_impl::kick_drift_vec<false>;
}
CloseKick close_kick_avx512(bool spin) {
  return spin ? avx512_impl::close_kick_vec<true> : avx512_impl::close_kick_vec<false>;
}

}  // namespace rheo::engine
#pragma GCC diagnostic pop

#else

namespace rheo::engine {
KickDrift kick_drift_avx2(bool) { return nullptr; }
CloseKick close_kick_avx2(bool) { return nullptr; }
KickDrift kick_drift_avx512(bool) { return nullptr; }
CloseKick close_kick_avx512(bool) { return nullptr; }
}  // namespace rheo::engine

#endif
