#include "tests/oracles/reference_step.h"

#include <cmath>

namespace rheo::oracles {

ReferenceStep reference_step(const State& before, const ContactModel& p, double zeta, double dt,
                             const HistoryMap& histories) {
  ReferenceStep out;
  State& s = out.s;
  s = before;
  const int n = s.size();
  const double gdot = s.rate;
  const bool spin = p.friction();
  auto kick = [&] {
    for (int i = 0; i < n; ++i) {
      const double m = M_PI * s.radius[i] * s.radius[i];
      s.ux[i] += 0.5 * dt * s.fx[i] / m;
      s.uy[i] += 0.5 * dt * s.fy[i] / m;
      if (spin) s.omega[i] += 0.5 * dt * s.torque[i] / (0.5 * m * s.radius[i] * s.radius[i]);
    }
  };
  kick();
  s.strain += gdot * dt;
  s.time += dt;
  const double offset = (s.strain - std::floor(s.strain)) * s.L;
  for (int i = 0; i < n; ++i) {
    const double y0 = s.y[i];
    s.y[i] = y0 + s.uy[i] * dt;
    s.x[i] += (s.ux[i] + gdot * (y0 + 0.5 * s.uy[i] * dt)) * dt;
    // Leaving through the top re-enters at the bottom shifted by -offset.
    const double k = std::floor(s.y[i] / s.L);
    s.y[i] -= k * s.L;
    s.x[i] -= k * offset;
    s.x[i] -= s.L * std::floor(s.x[i] / s.L);
  }
  out.contact = reference_contact_forces(s, p, histories, dt);
  for (int i = 0; i < n; ++i) {
    const double m = M_PI * s.radius[i] * s.radius[i];
    s.fx[i] = out.contact.fx[i] - zeta * s.ux[i] - m * gdot * s.uy[i];
    s.fy[i] = out.contact.fy[i] - zeta * s.uy[i];
    s.torque[i] = spin ? out.contact.torque[i] : 0.0;
  }
  kick();
  ++s.step;
  return out;
}

}  // namespace rheo::oracles
