// The AVX2 and AVX-512 particle sweeps (particle_sweeps.h). Compiled for any
// x86-64 target: only these functions carry the wider instruction sets (GCC
// target pragmas), and they are called only when the CPU has them
// (simd_path.cpp). The sweeps are written once, in particle_sweeps_simd.inc,
// over the traits the pair kernel uses (simd_traits_avx2.inc,
// simd_traits_avx512.inc), inside anonymous namespaces; nothing from a
// shared header is instantiated inside the target regions.
#include "worker/engine/particle_sweeps.h"
#include "worker/engine/pair_kernel.h"
#include "worker/engine/partner_windows.h"

#if defined(__x86_64__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

#include <cstdint>
#include <cstring>

namespace rheo::engine {

#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2_impl {
namespace {
#include "worker/engine/simd_traits_avx2.inc"
#include "worker/engine/particle_sweeps_simd.inc"
#include "worker/engine/pair_gather.inc"
}  // namespace
KickDrift kick_drift(bool spin) { return spin ? kick_drift_vec<V, true> : kick_drift_vec<V, false>; }
CloseKick close_kick(bool spin) { return spin ? close_kick_vec<V, true> : close_kick_vec<V, false>; }
CloseKickDrift close_kick_drift(bool spin) {
  return spin ? close_kick_drift_vec<V, true> : close_kick_drift_vec<V, false>;
}
PairGather gather(bool friction) { return friction ? gather_pair_forces_vec<true> : gather_pair_forces_vec<false>; }
}  // namespace avx2_impl
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f")
namespace avx512_impl {
namespace {
#include "worker/engine/simd_traits_avx512.inc"
#include "worker/engine/particle_sweeps_simd.inc"
}  // namespace
KickDrift kick_drift(bool spin) { return spin ? kick_drift_vec<V, true> : kick_drift_vec<V, false>; }
CloseKick close_kick(bool spin) { return spin ? close_kick_vec<V, true> : close_kick_vec<V, false>; }
CloseKickDrift close_kick_drift(bool spin) {
  return spin ? close_kick_drift_vec<V, true> : close_kick_drift_vec<V, false>;
}
}  // namespace avx512_impl
#pragma GCC pop_options

KickDrift kick_drift_avx2(bool spin) { return avx2_impl::kick_drift(spin); }
CloseKick close_kick_avx2(bool spin) { return avx2_impl::close_kick(spin); }
PairGather gather_avx2(bool friction) { return avx2_impl::gather(friction); }
KickDrift kick_drift_avx512(bool spin) { return avx512_impl::kick_drift(spin); }
CloseKick close_kick_avx512(bool spin) { return avx512_impl::close_kick(spin); }
CloseKickDrift close_kick_drift_avx2(bool spin) { return avx2_impl::close_kick_drift(spin); }
CloseKickDrift close_kick_drift_avx512(bool spin) { return avx512_impl::close_kick_drift(spin); }

}  // namespace rheo::engine
#pragma GCC diagnostic pop

#else

namespace rheo::engine {
KickDrift kick_drift_avx2(bool) { return nullptr; }
CloseKick close_kick_avx2(bool) { return nullptr; }
PairGather gather_avx2(bool) { return nullptr; }
KickDrift kick_drift_avx512(bool) { return nullptr; }
CloseKick close_kick_avx512(bool) { return nullptr; }
CloseKickDrift close_kick_drift_avx2(bool) { return nullptr; }
CloseKickDrift close_kick_drift_avx512(bool) { return nullptr; }
}  // namespace rheo::engine

#endif
