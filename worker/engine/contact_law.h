#pragma once
// The contact law of one pair (docs/model.md "Contact forces"), as a small pure
// function: geometry and velocities in, forces and the updated tangential
// history out. Loops, lists and memory live in forces.cpp.
//
//   F_n = k_n delta - gamma_n v_n          (not clipped; v_n > 0 separating)
//   xi  <- xi + v_t dt,  F_t = -k_t xi     (along t = (-n_y, n_x) on i)
//   |k_t xi| > mu max(F_n, 0): xi <- sign(xi) mu max(F_n, 0) / k_t
//
// Sliding dissipation of a reset (docs/model.md "Sliding dissipation"): the
// work the particles do on the spring over the step, paired as velocity
// Verlet pairs it (the half-step slip v_t dt = xi_trial - xi_old times the
// mean of the forces at both ends, k_t (xi_old + xi) / 2), minus the change
// of the spring energy 0.5 k_t (xi^2 - xi_old^2):
//   dE = 0.5 k_t (xi_old + xi) (xi_trial - xi).
// In steady sliding this is exactly mu F_n times the slip k_t-length
// (xi_trial - xi), Coulomb's force times sliding distance. The spring-only
// bookkeeping 0.5 k_t (xi_trial^2 - xi^2) differs from it by
// 0.5 k_t (xi_trial - xi)^2 per step, an O(dt) excess that left the steady
// shear power balance open by -2.2 % at dt = 0.05 (-1.1 % at dt = 0.025);
// with the form above it closes to 1e-4 (tests/validation).
// A contact that opens loses its spring energy 0.5 k_t xi^2.

#include <cmath>

namespace rheo::engine {

struct ContactParams {
  double kn = 1.0;
  double kt = 0.5;
  double gamma_n = 0.1;
  double mu = 1.0;

  // Tangential forces exist only with both a spring and a friction
  // coefficient; otherwise the contact is frictionless (no histories, no
  // torques, spins not integrated).
  bool friction() const { return mu > 0.0 && kt > 0.0; }
  bool dashpot() const { return gamma_n > 0.0; }
};

struct ContactForce {
  double fn = 0.0;            // normal force on i along +n
  double ft = 0.0;            // tangential force on i along t
  double xi = 0.0;            // updated history
  double slide_energy = 0.0;  // removed by the Coulomb reset this step
  bool sliding = false;
};

// delta > 0 is the overlap, vn = v_ij . n, vt the slip velocity
// v_ij . t - (R_i w_i + R_j w_j), xi_old the history, dt the history step
// (0 evaluates the force without advancing the history).
template <bool Friction, bool Dashpot>
inline ContactForce contact_force(const ContactParams& p, double delta, double vn, double vt,
                                  double xi_old, double dt) {
  ContactForce c;
  c.fn = p.kn * delta;
  if constexpr (Dashpot) c.fn -= p.gamma_n * vn;
  if constexpr (Friction) {
    const double trial = xi_old + vt * dt;
    const double cap = p.mu * (c.fn > 0.0 ? c.fn : 0.0);
    if (p.kt * std::fabs(trial) > cap) {
      c.xi = std::copysign(cap / p.kt, trial);
      c.slide_energy = 0.5 * p.kt * (xi_old + c.xi) * (trial - c.xi);
      c.sliding = true;
    } else {
      c.xi = trial;
    }
    c.ft = -p.kt * c.xi;
  }
  (void)vt;
  (void)xi_old;
  (void)dt;
  return c;
}

// Energy lost when a contact with history xi opens (docs/model.md "Coulomb").
inline double opening_energy(const ContactParams& p, double xi) { return 0.5 * p.kt * xi * xi; }

}  // namespace rheo::engine
