#pragma once
// Mechanical energy of a configuration (docs/model.md units: density 1, so
// m = pi R^2, I = m R^2 / 2): kinetic (translation in peculiar velocities,
// rotation) plus the elastic energy of the contact springs, k_n delta^2 / 2 and
// k_t xi^2 / 2 = F_t^2 / (2 k_t). Valid without a dashpot (gamma_n = 0), when
// the contact's normal force is k_n delta.

#include <cmath>

#include "common/job_spec.h"
#include "worker/geometry/configuration.h"

namespace stability {

inline double kinetic_energy(const rheo::Configuration& c) {
  double e = 0.0;
  for (int i = 0; i < c.size(); ++i) {
    const double r2 = c.radius[i] * c.radius[i];
    const double m = M_PI * r2;
    if (!c.ux.empty()) e += 0.5 * m * (c.ux[i] * c.ux[i] + c.uy[i] * c.uy[i]);
    if (!c.omega.empty()) e += 0.25 * m * r2 * c.omega[i] * c.omega[i];
  }
  return e;
}

inline double elastic_energy(const rheo::Configuration& c, const rheo::ModelParams& m) {
  double e = 0.0;
  for (const rheo::Contact& k : c.contacts) {
    if (k.fn > 0) e += 0.5 * k.fn * k.fn / m.kn;
    if (m.kt > 0) e += 0.5 * k.ft * k.ft / m.kt;
  }
  return e;
}

}  // namespace stability
