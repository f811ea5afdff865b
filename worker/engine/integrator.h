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

#include "worker/engine/contact_law.h"
#include "worker/engine/neighbor_list.h"
#include "worker/engine/state.h"

namespace rheo::engine {

struct Dynamics {
  ContactParams contact;
  double zeta = 0.1;
  double dt = 0.05;
  int sort_interval = 100;  // spatially sort every this many list builds (0: never)
};

// Fills s.fx, s.fy, s.torque with the total force at the current state
// without advancing the histories (used at the start of a run).
void compute_forces(State& s, NeighborList& nl, const Dynamics& d);

// One step; returns the sliding energy dissipated during it.
double verlet_step(State& s, NeighborList& nl, const Dynamics& d);

}  // namespace rheo::engine
