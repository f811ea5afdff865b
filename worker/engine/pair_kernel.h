#pragma once
// The contact-pair kernel: for a range [k0, k1) of listed pairs (Verlet half
// list, pair k = (owner[k], partner[k])), the pair force on the owner and the
// updated tangential history, written per pair. Nothing is accumulated per
// particle here; the gather (pass 2 of forces.h, particle_sweeps.h) sums the
// per-pair forces into each particle in a fixed order, so the result does
// not depend on how ranges are split over threads (docs/model.md "Contact
// kernel and threads").
//
// Per pair, every path computes exactly the scalar contact law of
// contact_law.h with the same operations in the same order (no FMA: the
// build has -ffp-contract=off and the vector kernels use separate multiplies
// and adds), so the paths give the same bits. Pairs that do not touch get
// zero force; with friction, their history is retired (xi = 0, its spring
// energy booked as dissipated) and their sliding flag cleared.

#include <cstdint>

#include "worker/engine/contact_law.h"
#include "worker/engine/partner_windows.h"
#include "worker/engine/simd_path.h"
#include "worker/geometry/lees_edwards.h"

namespace rheo::engine {

// The windows of the W partners p[0 .. W) (W <= 8) among n particles.
PartnerWindows partner_windows_of(const std::int32_t* p, int W, int n);

// The windows of the full vectors of W pairs from k0 (those the kernel's
// vector loop takes): entry k / W for the vector that starts at pair k (k0,
// k0 + W, ...; distinct for ranges that do not overlap).
void find_partner_windows(const std::int32_t* partner, int k0, int k1, int n, int W, PartnerWindows* out);

// Doubles per pair in PairKernelArgs::f.
constexpr int kPairForceStride = 4;

struct PairKernelArgs {
  // Per particle (n of them).
  int n = 0;
  const double* x;
  const double* y;
  const double* ux;
  const double* uy;
  const double* w;
  const double* R;
  // Per listed pair. Owners ascend (the CSR half list): the vector kernels
  // rely on it to load the owners of W pairs in one piece.
  const std::int32_t* owner;
  const std::int32_t* partner;
  double* xi;              // history, read and updated (friction only)
  // Sliding flags, written (friction only) unless nullptr: only measure(),
  // configuration() and checkpoints read them, between run segments, so the
  // integrator asks for them on the last step of each segment alone (a step
  // without them is about 4 % faster).
  std::uint8_t* sliding;
  // The pair force on the owner, kPairForceStride doubles per pair:
  // (F_x, F_y, F_t, 0), F_t the tangential component along t (0 without
  // friction). One 32-byte record per pair, so that the gather reads each
  // pair in one load (particle_sweeps.h, PairGather).
  double* f;
  const PartnerWindows* windows = nullptr;  // by k / W (vector kernels; nullptr: found per vector)
  LeesEdwardsBox box;
  double gdot = 0.0;
  ContactParams p;
  double hist_dt = 0.0;    // 0: evaluate without advancing histories
};

// Returns the energy dissipated by Coulomb resets and opened contacts in the
// range, summed in pair order.
using PairKernel = double (*)(const PairKernelArgs&, int k0, int k1);

// The kernel of a path for the model's fast path (friction on/off x dashpot
// on/off).
PairKernel pair_kernel(SimdPath path, bool friction, bool dashpot);
// Pairs per vector of that kernel (1: the scalar kernel, which needs no windows).
int pair_kernel_width(SimdPath path);

// The portable kernel (plain and baseline paths); declared for the vector
// kernels' remainders.
template <bool Friction, bool Dashpot>
double pair_kernel_scalar(const PairKernelArgs& a, int k0, int k1);

// The x86-64 vector kernels (pair_kernel_x86.cpp); nullptr off x86-64.
PairKernel pair_kernel_avx2(bool friction, bool dashpot);
PairKernel pair_kernel_avx512(bool friction, bool dashpot);

}  // namespace rheo::engine
