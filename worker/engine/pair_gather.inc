// The AVX2 gather of pass 2 (particle_sweeps.h), written with GCC vector
// extensions over the 32-byte pair-force records (F_x, F_y, F_t, 0) of
// pair_kernel.h: one load, one multiply and one add per pair.
// particle_sweeps_x86.cpp includes it inside its AVX2 region. Per record
// lane it performs the operations of the portable gather
// (gather_pair_forces_portable, particle_sweeps.cpp) in the same order:
// gx -= F_x is gx + F_x * -1, gt += contact_torque(R, F_t) = -(R F_t) is
// gt + F_t * -R, and x * 1 is x, all exact, so both give the same bits.
// No includes: the including file provides <cstdint>, <cstring> and
// worker/engine/pair_kernel.h.

template <bool Friction>
void gather_pair_forces_vec(const PairGatherArgs& a, int i0, int i1) {
  typedef double v4 __attribute__((vector_size(32)));
  const std::int32_t* __restrict start = a.start;
  const std::int32_t* __restrict rs = a.rev_start;
  const std::int32_t* __restrict rp = a.rev_pair;
  const double* __restrict f = a.f;
  for (int i = i0; i < i1; ++i) {
    const double mR = -a.R[i];
    // As partner of earlier particles (their pair force with the minus sign)...
    const v4 as_partner = {-1.0, -1.0, mR, 0.0};
    v4 g = {0.0, 0.0, 0.0, 0.0};
    for (int q = rs[i]; q < rs[i + 1]; ++q) {
      v4 r;
      std::memcpy(&r, f + kPairForceStride * rp[q], sizeof r);  // one record, one unaligned load
      g = g + r * as_partner;
    }
    // ...then its own pairs, summed apart and added at the end.
    const v4 as_owner = {1.0, 1.0, mR, 0.0};
    v4 o = {0.0, 0.0, 0.0, 0.0};
    for (int k = start[i]; k < start[i + 1]; ++k) {
      v4 r;
      std::memcpy(&r, f + kPairForceStride * k, sizeof r);
      o = o + r * as_owner;
    }
    const v4 t = g + o;
    a.fx[i] = t[0];
    a.fy[i] = t[1];
    if constexpr (Friction) a.tq[i] = t[2];
  }
}
