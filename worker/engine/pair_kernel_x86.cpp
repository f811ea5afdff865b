// The AVX2 and AVX-512 contact-pair kernels (pair_kernel.h). Compiled for
// any x86-64 target: only these functions carry the wider instruction sets
// (GCC target pragmas), and they are called only when the CPU reports them
// (simd_path.cpp), so the binary stays portable. The kernel is written once,
// in pair_kernel_simd.inc, over a small traits class per instruction set
// (simd_traits_avx2.inc, simd_traits_avx512.inc; the particle sweeps use the
// same ones). Nothing from a shared header is instantiated inside the target
// regions, and what they define has internal linkage (anonymous
// namespaces), so no wide instruction can leak into baseline code through
// inline functions the linker merges: the traits use intrinsics only, and
// the remainder calls the baseline kernel of pair_kernel_scalar.cpp.
#include "worker/engine/pair_kernel.h"

#if defined(__x86_64__)
// GCC 12's AVX-512 intrinsics start from _mm512_undefined_pd() and trip
// -Wmaybe-uninitialized inside its own headers (a compiler bug, not ours).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

namespace rheo::engine {

#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2_impl {

namespace {
#include "worker/engine/simd_traits_avx2.inc"

#include "worker/engine/pair_kernel_simd.inc"
}  // namespace

PairKernel kernel(bool friction, bool dashpot) { return pair_kernel_vec_for<V>(friction, dashpot); }

}  // namespace avx2_impl
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f")
namespace avx512_impl {

namespace {
#include "worker/engine/simd_traits_avx512.inc"

#include "worker/engine/pair_kernel_simd.inc"
}  // namespace

PairKernel kernel(bool friction, bool dashpot) { return pair_kernel_vec_for<V>(friction, dashpot); }

}  // namespace avx512_impl
#pragma GCC pop_options

PairKernel pair_kernel_avx2(bool friction, bool dashpot) { return avx2_impl::kernel(friction, dashpot); }
PairKernel pair_kernel_avx512(bool friction, bool dashpot) { return avx512_impl::kernel(friction, dashpot); }

}  // namespace rheo::engine
#pragma GCC diagnostic pop

#else  // not x86-64: the plain path only

namespace rheo::engine {
PairKernel pair_kernel_avx2(bool, bool) { return nullptr; }
PairKernel pair_kernel_avx512(bool, bool) { return nullptr; }
}  // namespace rheo::engine

#endif
