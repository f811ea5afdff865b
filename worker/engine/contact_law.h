#pragma once
// The contact law of one pair (docs/model.md "Contact forces"): the engine's
// one statement of it, as small pure functions (the evaluator). Every user of
// the law calls these: the pair kernel (forces, histories, sliding energy;
// its vector form in pair_kernel_simd.inc does the same operations lane by
// lane and is tested against them), the gather (torques), measure() (stress,
// dashpot dissipation), stored_energy() (springs) and the preparation (the
// frictionless springs FIRE minimises). Loops, lists and memory live in the
// callers; the geometry of a pair (r_ij, n, the overlap) is the caller's too.
//
//   F_n = k_n delta - gamma_n v_n          (not clipped; v_n > 0 separating)
//   xi  <- xi + v_t dt,  F_t = -k_t xi     (along t = (-n_y, n_x) on i)
//   |xi| > xi_max = (mu / k_t) max(F_n, 0): xi <- sign(xi) xi_max
//   tau_i = -R_i F_t, tau_j = -R_j F_t
//   U = 0.5 k_n delta^2 + 0.5 k_t xi^2,   dashpot power gamma_n v_n^2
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
//
// The all-pairs oracles the fast paths and measure() are tested against are
// written apart from this file (tests/oracles/, docs/model.md "Oracles").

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
  // The history's Coulomb bound per unit of normal force: |xi| <= (mu / k_t)
  // max(F_n, 0), i.e. |F_t| <= mu max(F_n, 0). One multiply per contact in
  // place of a division (the divider is the pair kernel's busiest unit).
  double mu_over_kt() const { return mu / kt; }
  bool dashpot() const { return gamma_n > 0.0; }
};

// Normal force on i along +n for an overlap delta > 0 and normal relative
// velocity vn = v_ij . n; Dashpot = false leaves the dashpot term out (the
// fast path for gamma_n = 0, and the frictionless springs of the preparation).
template <bool Dashpot = true>
inline double normal_force(const ContactParams& p, double delta, double vn) {
  double fn = p.kn * delta;
  if constexpr (Dashpot) fn -= p.gamma_n * vn;
  (void)vn;
  return fn;
}

// Tangential force on i along t for the history xi.
inline double tangential_force(const ContactParams& p, double xi) { return -p.kt * xi; }

// The pair force on i, F = fn n + ft t with t = (-n_y, n_x); -F on j.
inline void pair_force(double fn, double ft, double nx, double ny, double& fx, double& fy) {
  fx = fn * nx - ft * ny;
  fy = fn * ny + ft * nx;
}

// Torque of the tangential force on a disk of radius R (the same sign on
// both disks of a pair: the contact point is at -R n from i and at +R n from
// j, and the force flips with it). Written -(R ft) so that the gather's
// "gt += contact_torque(R, ft)" compiles to the subtraction it replaced.
inline double contact_torque(double R, double ft) { return -(R * ft); }

// Stored energy of the normal and of the tangential spring. The tangential
// one is also what a contact that opens dissipates.
inline double normal_spring_energy(const ContactParams& p, double delta) { return 0.5 * p.kn * delta * delta; }
inline double tangential_spring_energy(const ContactParams& p, double xi) { return 0.5 * p.kt * xi * xi; }
inline double opening_energy(const ContactParams& p, double xi) { return tangential_spring_energy(p, xi); }
inline double spring_energy(const ContactParams& p, double delta, double xi) {
  return normal_spring_energy(p, delta) + tangential_spring_energy(p, xi);
}

// Power the normal dashpot dissipates at normal relative velocity vn.
inline double dashpot_power(const ContactParams& p, double vn) { return p.gamma_n * vn * vn; }

struct ContactForce {
  double fn = 0.0;            // normal force on i along +n
  double ft = 0.0;            // tangential force on i along t
  double xi = 0.0;            // updated history
  double slide_energy = 0.0;  // removed by the Coulomb reset this step
  bool sliding = false;
};

// One force evaluation of the step: delta > 0 is the overlap, vn = v_ij . n,
// vt the slip velocity v_ij . t - (R_i w_i + R_j w_j), xi_old the history,
// dt the history step (0 evaluates the force without advancing the history).
template <bool Friction, bool Dashpot>
inline ContactForce contact_force(const ContactParams& p, double delta, double vn, double vt,
                                  double xi_old, double dt) {
  ContactForce c;
  c.fn = normal_force<Dashpot>(p, delta, vn);
  if constexpr (Friction) {
    const double trial = xi_old + vt * dt;
    const double xi_max = p.mu_over_kt() * (c.fn > 0.0 ? c.fn : 0.0);
    if (std::fabs(trial) > xi_max) {
      c.xi = std::copysign(xi_max, trial);
      c.slide_energy = 0.5 * p.kt * (xi_old + c.xi) * (trial - c.xi);
      c.sliding = true;
    } else {
      c.xi = trial;
    }
    c.ft = tangential_force(p, c.xi);
  }
  (void)vt;
  (void)xi_old;
  (void)dt;
  return c;
}

}  // namespace rheo::engine
