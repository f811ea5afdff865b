#include "worker/engine/forces.h"

#include <algorithm>

namespace rheo::engine {

void ContactPass::bind(State& s, NeighborList& nl, const ContactParams& p, double hist_dt, SimdPath path,
                       bool sliding_flags) {
  friction_ = p.friction();
  kernel_ = pair_kernel(path, friction_, p.dashpot());
  const std::size_t pairs = nl.partner.size();
  // Room for 4 pairs per particle, as the list keeps (no allocation in the step).
  const std::size_t room = std::max(pairs, static_cast<std::size_t>(4 * s.size()));
  for (auto* v : {&fx_, &fy_, &ft_}) {
    if (v->capacity() < room) v->reserve(room);
    v->resize(pairs);
  }
  const std::size_t chunks = static_cast<std::size_t>(force_chunks(s.size()));
  chunk_slide_.resize(chunks);
  // The partner windows of the vector kernels, found per chunk when the list
  // has changed since (pair_chunk).
  const int width = pair_kernel_width(path);
  if (width != width_) chunk_windows_.assign(chunks, 0);
  width_ = width;
  if (width_ > 1) {
    if (windows_.capacity() < room / width_ + 1) windows_.reserve(room / width_ + 1);
    windows_.resize(pairs / width_ + 1);
    chunk_windows_.resize(chunks, 0);
  }
  PairKernelArgs& a = args_;
  a.n = s.size();
  a.x = s.x.data();
  a.y = s.y.data();
  a.ux = s.ux.data();
  a.uy = s.uy.data();
  a.w = s.omega.data();
  a.R = s.radius.data();
  a.owner = nl.owner.data();
  a.partner = nl.partner.data();
  a.xi = nl.xi.data();
  a.sliding = sliding_flags ? nl.sliding.data() : nullptr;
  a.fx = fx_.data();
  a.fy = fy_.data();
  a.ft = ft_.data();
  a.windows = width_ > 1 ? windows_.data() : nullptr;
  a.box = LeesEdwardsBox(s.L, s.offset());
  a.gdot = s.rate;
  a.p = p;
  a.hist_dt = hist_dt;
}

void ContactPass::pair_chunk(const NeighborList& nl, int c) {
  const int n = static_cast<int>(nl.start.size()) - 1;
  const int i0 = c * kForceChunk, i1 = std::min(n, i0 + kForceChunk);
  const int k0 = nl.start[i0], k1 = nl.start[i1];
  if (width_ > 1 && chunk_windows_[c] != nl.layout_version()) {
    find_partner_windows(nl.partner.data(), k0, k1, n, width_, windows_.data());
    chunk_windows_[c] = nl.layout_version();
  }
  chunk_slide_[c] = kernel_(args_, k0, k1);
}

namespace {

template <bool Friction>
void gather_range(State& s, const NeighborList& nl, const double* __restrict pfx, const double* __restrict pfy,
                  const double* __restrict pft, int i0, int i1) {
  const std::int32_t* __restrict start = nl.start.data();
  const std::int32_t* __restrict rs = nl.rev_start.data();
  const std::int32_t* __restrict rp = nl.rev_pair.data();
  const double* __restrict R = s.radius.data();
  double* __restrict fx = s.fx.data();
  double* __restrict fy = s.fy.data();
  double* __restrict tq = s.torque.data();
  for (int i = i0; i < i1; ++i) {
    // As partner j of earlier particles (their scatter fx[j] -= F came first)...
    double gx = 0.0, gy = 0.0, gt = 0.0;
    for (int q = rs[i]; q < rs[i + 1]; ++q) {
      const int k = rp[q];
      gx -= pfx[k];
      gy -= pfy[k];
      if constexpr (Friction) gt += contact_torque(R[i], pft[k]);  // with the pair's F_t
    }
    // ...then its own pairs, summed apart and added at the end.
    double ox = 0.0, oy = 0.0, ot = 0.0;
    for (int k = start[i]; k < start[i + 1]; ++k) {
      ox += pfx[k];
      oy += pfy[k];
      if constexpr (Friction) ot += contact_torque(R[i], pft[k]);
    }
    fx[i] = gx + ox;
    fy[i] = gy + oy;
    if constexpr (Friction) tq[i] = gt + ot;
  }
}

}  // namespace

void ContactPass::gather(State& s, const NeighborList& nl, int i0, int i1) const {
  if (friction_)
    gather_range<true>(s, nl, fx_.data(), fy_.data(), ft_.data(), i0, i1);
  else
    gather_range<false>(s, nl, fx_.data(), fy_.data(), ft_.data(), i0, i1);
}

double ContactPass::slide_energy() const {
  double slide = 0.0;
  for (double e : chunk_slide_) slide += e;
  return slide;
}

double add_contact_forces(State& s, NeighborList& nl, const ContactParams& p, double hist_dt, SimdPath path) {
  ContactPass pass;
  pass.bind(s, nl, p, hist_dt, path);
  for (int c = 0; c < pass.chunks(); ++c) pass.pair_chunk(nl, c);
  const std::vector<double> fx0 = s.fx, fy0 = s.fy, tq0 = s.torque;
  pass.gather(s, nl, 0, s.size());
  for (int i = 0; i < s.size(); ++i) {
    s.fx[i] += fx0[i];
    s.fy[i] += fy0[i];
    if (p.friction()) s.torque[i] += tq0[i];  // frictionless: the gather leaves torques alone
  }
  return pass.slide_energy();
}

}  // namespace rheo::engine
