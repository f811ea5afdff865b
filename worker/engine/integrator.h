#pragma once
// Velocity Verlet in peculiar velocities (docs/model.md "Equations of motion"):
//   m du/dt = F_contact - zeta u - m gdot u_y x_hat,   I dw/dt = tau,
//   dr/dt   = u + gdot y x_hat.
// One step (docs/model.md "Integrator"):
//   1. half kick with the force of the previous step: u += (dt/2) F / m
//   2. drift: y += u_y dt, x += (u_x + gdot (y + u_y dt / 2)) dt (the exact
//      affine drift for y linear in t), strain += gdot dt, wrap (Lees-Edwards)
//   3. rebuild the list if the displacement criterion says so
//   4. forces at the new positions with the half-step velocities (the usual
//      DEM choice for the velocity-dependent dashpot, drag, shear term and
//      slip velocity; it makes those terms first order in dt, the
//      conservative part stays second order)
//   5. second half kick: u += (dt/2) F / m.
// With threads, each sweep is split over chunks of particles (or of their
// pairs) and every sum keeps an order that does not depend on the split, so
// the bits are the same for every thread count (docs/model.md "Contact
// kernel and threads").

#include <memory>

#include "worker/engine/contact_law.h"
#include "worker/engine/forces.h"
#include "worker/engine/neighbor_list.h"
#include "worker/engine/simd_path.h"
#include "worker/engine/state.h"
#include "worker/engine/thread_team.h"

namespace rheo::engine {

struct Dynamics {
  ContactParams contact;
  double zeta = 0.1;
  double dt = 0.05;
  int sort_interval = 100;  // spatially sort every this many list builds (0: never)
};

// How a step is executed: not part of the trajectory (same bits for every
// value), so not part of the job or the checkpoint.
struct Execution {
  int threads = 1;
  SimdPath simd = SimdPath::baseline;
};

// The scratch a step reuses (per-pair forces, per-chunk maxima), the
// thread team, (re)made for Execution::threads when that changes, and the
// split of each of its sweeps over the team (the closing sweep of one step
// fused with the first of the next being one of them).
struct StepScratch {
  ContactPass pass;
  std::vector<double> chunk_max;
  std::unique_ptr<ThreadTeam> team;
  Balance kick_drift_split, pair_split, close_split, close_drift_split;
  ThreadTeam& team_for(int threads) {
    if (!team || team->size() != threads) team = std::make_unique<ThreadTeam>(threads);
    return *team;
  }
};

// Fills s.fx, s.fy, s.torque with the total force at the current state
// without advancing the histories (used at the start of a run).
void compute_forces(State& s, NeighborList& nl, const Dynamics& d, StepScratch& w, const Execution& ex);

// `steps` steps, adding the sliding energy each dissipates to `slide` in
// step order (the same sum as step by step). The sliding flags (nl.sliding)
// are those of the last step's evaluation, written by that step alone.
void verlet_steps(State& s, NeighborList& nl, const Dynamics& d, StepScratch& w, const Execution& ex,
                  std::int64_t steps, double& slide);

}  // namespace rheo::engine
