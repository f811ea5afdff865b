#include "worker/engine/integrator.h"

#include <algorithm>

#include "worker/engine/forces.h"
#include "worker/engine/particle_sweeps.h"
#include "worker/geometry/lees_edwards.h"

namespace rheo::engine {
namespace {

bool sort_due(const NeighborList& nl, const Dynamics& d) {
  return d.sort_interval > 0 && nl.builds() % d.sort_interval == 0;
}

int chunk_end(int c, int n) { return std::min(n, (c + 1) * kForceChunk); }

}  // namespace

void compute_forces(State& s, NeighborList& nl, const Dynamics& d, StepScratch& w, const Execution& ex) {
  ThreadTeam& team = w.team_for(ex.threads);
  if (static_cast<int>(nl.start.size()) != s.size() + 1) nl.build(s, sort_due(nl, d), &team);
  const int n = s.size();
  if (!d.contact.friction()) std::fill(s.torque.begin(), s.torque.end(), 0.0);
  w.pass.bind(s, nl, d.contact, 0.0, ex.simd);
  const int nc = w.pass.chunks();
  team.parallel_for(nc, [&](int c0, int c1) {
    for (int c = c0; c < c1; ++c) w.pass.pair_chunk(nl, c);
  });
  team.parallel_for(nc, [&](int c0, int c1) { w.pass.gather(c0 * kForceChunk, chunk_end(c1 - 1, n)); });
  for (int i = 0; i < n; ++i) {
    s.fx[i] += -d.zeta * s.ux[i] - s.mass[i] * s.rate * s.uy[i];
    s.fy[i] += -d.zeta * s.uy[i];
  }
}

void verlet_steps(State& s, NeighborList& nl, const Dynamics& d, StepScratch& w, const Execution& ex,
                  std::int64_t steps, double& slide) {
  if (steps <= 0) return;
  const double h = 0.5 * d.dt;
  const bool spin = d.contact.friction();
  const int n = s.size();
  const int nc = force_chunks(n);
  w.chunk_max.resize(static_cast<std::size_t>(nc));
  ThreadTeam& team = w.team_for(ex.threads);
  const KickDrift kick_drift = kick_drift_for(ex.simd, spin);
  const CloseKick close_kick = close_kick_for(ex.simd, spin);
  const CloseKickDrift close_kick_drift = close_kick_drift_for(ex.simd, spin);
  // A step's three sweeps over chunks: half kick and drift; the pair
  // kernel (after the list build, when due); the gather and the closing
  // kick. The force arrays are assigned by the gather, so they need no
  // zeroing. The closing sweep of one step and the first sweep of the next
  // run as one sweep of the team: a thread closes its chunks, then kicks and
  // drifts the same chunks, which needs nothing of the other threads'
  // chunks, so a step waits for the team twice instead of three times. Each
  // particle sees the same operations in the same order as with three
  // sweeps, so the bits are those of one thread. Within that sweep the
  // closing kick and the next kick and drift are one pass per chunk
  // (close_kick_drift: 4 % faster at N = 2500 than two, 7 % at 10000),
  // after the gather of the thread's whole block. (Calling the closing kick
  // and the drift one after the other per chunk without fusing their loops,
  // the gather chunk by chunk before each fused pass, or the gather right
  // after each chunk's pair kernel, measured 3-10 % slower on one thread:
  // docs/performance.md.)
  // The arguments are taken afresh for every sweep: a list build with a
  // spatial sort swaps the state's arrays for permuted ones.
  CloseKickArgs ca{};
  auto close_args = [&] {
    ca = CloseKickArgs{s.fx.data(),     s.fy.data(),   s.ux.data(),       s.uy.data(),          s.omega.data(),
                       s.torque.data(), s.mass.data(), s.inv_mass.data(), s.inv_inertia.data(), d.zeta,
                       s.rate,          h};
  };
  auto close = [&](int c0, int c1) {
    const int i0 = c0 * kForceChunk, i1 = chunk_end(c1 - 1, n);
    w.pass.gather(i0, i1);
    close_kick(ca, i0, i1);
  };
  for (std::int64_t k = 0; k < steps; ++k) {
    s.strain += s.rate * d.dt;
    s.time += d.dt;
    const KickDriftArgs ka{s.x.data(),       s.y.data(),       s.ux.data(), s.uy.data(), s.omega.data(),
                           nl.disp_x.data(), nl.disp_y.data(), s.fx.data(), s.fy.data(), s.torque.data(),
                           s.inv_mass.data(), s.inv_inertia.data(), LeesEdwardsBox(s.L, s.offset()), h, d.dt, s.rate};
    auto drift = [&](int c0, int c1) {
      for (int c = c0; c < c1; ++c) w.chunk_max[c] = kick_drift(ka, c * kForceChunk, chunk_end(c, n));
    };
    if (k == 0) {
      team.parallel_for(nc, drift, &w.kick_drift_split);
    } else {
      close_args();
      team.parallel_for(nc, [&](int c0, int c1) {
        w.pass.gather(c0 * kForceChunk, chunk_end(c1 - 1, n));  // of step k - 1
        for (int c = c0; c < c1; ++c) w.chunk_max[c] = close_kick_drift(ca, ka, c * kForceChunk, chunk_end(c, n));
      }, &w.close_drift_split);
    }
    double max_d2 = 0.0;
    for (double m : w.chunk_max) max_d2 = std::max(max_d2, m);
    if (nl.needs_rebuild(max_d2, s.strain)) nl.build(s, sort_due(nl, d), &team);
    // The sliding flags are read only between run segments (measure(),
    // configuration(), checkpoints): the last step's evaluation writes them
    // for every pair.
    w.pass.bind(s, nl, d.contact, d.dt, ex.simd, /*sliding_flags=*/k + 1 == steps);
    team.parallel_for(nc, [&](int c0, int c1) {
      for (int c = c0; c < c1; ++c) w.pass.pair_chunk(nl, c);
    }, &w.pair_split);
    slide += w.pass.slide_energy();
  }
  close_args();
  team.parallel_for(nc, close, &w.close_split);
  s.step += steps;  // every step is whole only now
}

}  // namespace rheo::engine
