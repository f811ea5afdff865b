#pragma once
// The oracle of one step of the dynamics, for the sliding channel of the
// dissipation (Gamma_slide, which the runner takes as the change of the
// engine's slide_energy() over an interval divided by its duration): one
// velocity-Verlet step written from docs/model.md "Integrator", with the
// all-pairs forces of reference_forces.h, its own drift and its own
// Lees-Edwards wrap (floor), no neighbour list:
//   u += (dt/2) F(t)/m, w += (dt/2) tau(t)/I (spins only with friction);
//   y += u_y dt, x += (u_x + gdot (y + u_y dt/2)) dt, strain += gdot dt, wrap;
//   contact forces at the new positions with the half-step velocities,
//   histories advanced by v_t dt; F = F_contact - zeta u - m gdot u_y x;
//   u += (dt/2) F/m, w += (dt/2) tau/I.
// F(t) and tau(t) are the state's force arrays (the total force of the last
// evaluation, as the engine keeps them).

#include "tests/oracles/reference_forces.h"

namespace rheo::oracles {

struct ReferenceStep {
  State s;               // after the step; fx, fy, torque the new total force and torque
  ReferenceForces contact;  // the step's contact evaluation: histories, sliding pairs, slide energy
};

ReferenceStep reference_step(const State& before, const ContactModel& p, double zeta, double dt,
                             const HistoryMap& histories);

}  // namespace rheo::oracles
