#pragma once
// Contact forces in two passes (docs/model.md "Contact kernel and threads"):
//  1. the pair kernel (pair_kernel.h, one of the SIMD paths) computes each
//     listed pair's force once into per-pair buffers and advances its
//     history, chunk by chunk (kForceChunk particles' pairs per chunk);
//  2. each particle gathers its pairs in a fixed order: first the pairs that
//     list it as partner (ascending pair index) with the minus sign, then
//     its own pairs (ascending), exactly the order in which the one-pass
//     scatter loop used to add them.
// Chunks and particles are independent within a pass, so any split over
// threads gives the same bits; the sliding energy is summed per chunk in pair
// order, then over chunks in chunk order.

#include <vector>

#include "worker/engine/contact_law.h"
#include "worker/engine/neighbor_list.h"
#include "worker/engine/pair_kernel.h"
#include "worker/engine/particle_sweeps.h"
#include "worker/engine/simd_path.h"
#include "worker/engine/state.h"

namespace rheo::engine {

// Particles per chunk of the per-pair pass (and of the per-particle sweeps).
// Fixed, not derived from the thread count: it sets the order in which the
// sliding energy is summed.
constexpr int kForceChunk = 64;
inline int force_chunks(int n) { return (n + kForceChunk - 1) / kForceChunk; }

// The per-pair buffers of one evaluation and the kernel bound to them.
class ContactPass {
 public:
  // Binds the kernel of `path` to the current state and list (after any
  // rebuild) and sizes the buffers; allocation-free once warmed up. Without
  // `sliding_flags` the evaluation leaves nl.sliding alone (pair_kernel.h).
  void bind(State& s, NeighborList& nl, const ContactParams& p, double hist_dt, SimdPath path,
            bool sliding_flags = true);
  // Pass 1 for one chunk of particles.
  void pair_chunk(const NeighborList& nl, int c);
  // Pass 2 for particles [i0, i1): their total contact force and (with
  // friction) torque, assigned to the bound state's fx, fy, torque.
  void gather(int i0, int i1) const { gather_(gather_args_, i0, i1); }
  // The dissipated energy of the evaluation, chunk partials in chunk order.
  double slide_energy() const;
  int chunks() const { return static_cast<int>(chunk_slide_.size()); }
  // Heap bytes of the buffers.
  std::size_t bytes() const {
    return (f_.capacity() + chunk_slide_.capacity()) * sizeof(double) +
           windows_.capacity() * sizeof(PartnerWindows) + chunk_windows_.capacity() * sizeof(std::uint64_t);
  }

 private:
  PairKernel kernel_ = nullptr;
  PairKernelArgs args_{};
  PairGather gather_ = nullptr;
  PairGatherArgs gather_args_{};
  std::vector<double> f_;  // the pair-force records, kPairForceStride per pair
  std::vector<double> chunk_slide_;
  int width_ = 0;                              // pairs per vector of the kernel (1: scalar)
  std::vector<PartnerWindows> windows_;        // by k / width_
  std::vector<std::uint64_t> chunk_windows_;   // the list layout each chunk's windows were found for
};

// Both passes on one thread with the default path, adding the contact forces
// to s.fx, s.fy, s.torque; returns the dissipated energy (as the step does).
double add_contact_forces(State& s, NeighborList& nl, const ContactParams& p, double hist_dt,
                          SimdPath path = default_simd_path());

}  // namespace rheo::engine
