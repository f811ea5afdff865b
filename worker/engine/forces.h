#pragma once
// The fast contact-force loop over the Verlet half list: the one place where
// the contact law meets the particles. Branch-free specialisations for the
// terms that are off (no friction: no histories, no torques; no dashpot).

#include "worker/engine/contact_law.h"
#include "worker/engine/neighbor_list.h"
#include "worker/engine/state.h"

namespace rheo::engine {

// Adds the contact forces and torques of every listed pair to s.fx, s.fy,
// s.torque, advances the histories in nl by hist_dt (0: evaluate only) with
// the current velocities, records the sliding flags, and returns the energy
// removed by Coulomb resets and by opened contacts.
double add_contact_forces(State& s, NeighborList& nl, const ContactParams& p, double hist_dt);

}  // namespace rheo::engine
