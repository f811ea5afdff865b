#include "worker/engine/forces.h"

#include <algorithm>

namespace rheo::engine {

void ContactPass::bind(State& s, NeighborList& nl, const ContactParams& p, double hist_dt, SimdPath path,
                       bool sliding_flags) {
  kernel_ = pair_kernel(path, p.friction(), p.dashpot());
  gather_ = gather_for(path, p.friction());
  const std::size_t pairs = nl.partner.size();
  // Room for 4 pairs per particle, as the list keeps (no allocation in the step).
  const std::size_t room = std::max(pairs, static_cast<std::size_t>(4 * s.size()));
  if (f_.capacity() < kPairForceStride * room) f_.reserve(kPairForceStride * room);
  f_.resize(kPairForceStride * pairs);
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
  a.f = f_.data();
  a.windows = width_ > 1 ? windows_.data() : nullptr;
  a.box = LeesEdwardsBox(s.L, s.offset());
  a.gdot = s.rate;
  a.p = p;
  a.hist_dt = hist_dt;
  gather_args_ = PairGatherArgs{nl.start.data(), nl.rev_start.data(), nl.rev_pair.data(), s.radius.data(),
                            f_.data(),       s.fx.data(),    s.fy.data(),       s.torque.data()};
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
  pass.gather(0, s.size());
  for (int i = 0; i < s.size(); ++i) {
    s.fx[i] += fx0[i];
    s.fy[i] += fy0[i];
    if (p.friction()) s.torque[i] += tq0[i];  // frictionless: the gather leaves torques alone
  }
  return pass.slide_energy();
}

}  // namespace rheo::engine
