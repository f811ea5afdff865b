#pragma once
// The oracle of the measured observables (docs/model.md "Observables"): an
// all-pairs O(N^2) evaluation, written straight from the definitions with the
// textbook minimum image of reference_forces.h and the histories looked up by
// particle ids, sharing no loop, list or contact-law code with the engine's
// measure() and stored_energy():
//  - the stress tensor P_ab = (1/L^2) [sum_i m_i u_ia u_ib + sum_{i<j}
//    r_ij,a F_ij,b], its kinetic and contact parts apart, every component;
//  - the dissipation channels of one instant: Gamma = sigma gdot L^2 with
//    sigma = -P_yx, Gamma_visc = zeta sum |u_i|^2, Gamma_fric = Gamma -
//    Gamma_visc, Gamma_dashpot = sum gamma_n v_n^2 (Gamma_slide needs a step:
//    reference_step.h);
//  - the contact counts, the stored energy (kinetic, rotational, springs);
//  - the rate of change of the stored energy that the equations of motion of
//    docs/model.md give at this instant with every contact's history growing
//    by v_t (no Coulomb reset), from the oracle's own forces and torques:
//      dE/dt = sum_i [u_i . (F_i - zeta u_i - m_i gdot u_iy x) + w_i tau_i]
//              + sum_contacts [k_n delta d(delta)/dt + k_t xi v_t],
//    with d(delta)/dt = -v_n. Algebra turns it into Gamma - Gamma_visc -
//    Gamma_dashpot exactly (the instantaneous power balance), so comparing
//    the two tests measure()'s stress (the sign of the kinetic part included)
//    and dissipation against the dynamics, not only against a second copy of
//    the same formulas.
// Contact forces are those measure() defines: F_n from the current
// velocities, F_t = -k_t xi from the stored history (no Coulomb step).

#include "tests/oracles/reference_forces.h"

namespace rheo::oracles {

struct Tensor2 {
  double xx = 0, xy = 0, yx = 0, yy = 0;
};

struct ReferenceObservables {
  Tensor2 kinetic;  // (1/L^2) sum_i m_i u_ia u_ib
  Tensor2 contact;  // (1/L^2) sum_{i<j} r_ij,a F_ij,b, F_ij on i from j
  Tensor2 stress;   // kinetic + contact
  int n_contacts = 0, n_rattlers = 0;
  int n_across = 0;  // contacts whose minimum image crosses the y boundary (the offset enters)
  double z_nr = 0;
  double gamma = 0, gamma_visc = 0, gamma_fric = 0, gamma_dashpot = 0;
  double stored_energy = 0;       // kinetic + rotational + normal and tangential springs
  double stored_energy_rate = 0;  // dE/dt as above
  double power_scale = 0;         // sum of the magnitudes of the terms of dE/dt (for a rounding tolerance)
};

ReferenceObservables reference_observables(const State& s, const ContactModel& p, double zeta,
                                           const HistoryMap& xi);

}  // namespace rheo::oracles
