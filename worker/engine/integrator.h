#pragma once
// Velocity Verlet in peculiar velocities (MODEL.md "Equations"):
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

// A run of steps may leave each step's closing half kick (step 5 with the
// body forces) open and do it in the next step's first sweep (steps 1-2):
// the same arithmetic in the same order, so the same bits, with one sweep
// over the particle arrays per step fewer. Velocities and forces of an open
// step are half-updated; only a closed step's state may be looked at.
struct StepEnds {
  bool close_previous = false;  // the previous step was left open: close it first
  bool leave_open = false;      // leave this step's closing half kick for later
};

// One step; returns the sliding energy dissipated during it.
double verlet_step(State& s, NeighborList& nl, const Dynamics& d, StepEnds ends = {});
// The closing half kick of a step left open.
void close_step(State& s, const Dynamics& d);

}  // namespace rheo::engine
