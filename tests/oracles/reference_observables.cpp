#include "tests/oracles/reference_observables.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace rheo::oracles {

ReferenceObservables reference_observables(const State& s, const ContactModel& p, double zeta,
                                           const HistoryMap& xi) {
  const int n = s.size();
  const double gdot = s.rate;
  ReferenceObservables o;
  // Contact forces and torques per particle (for the power balance).
  std::vector<double> fx(n, 0.0), fy(n, 0.0), tq(n, 0.0);
  std::vector<int> degree(n, 0);
  std::vector<std::pair<int, int>> contacts;
  double power = 0.0, scale = 0.0;
  auto add_power = [&](double term) {
    power += term;
    scale += std::fabs(term);
  };
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      double dx, dy;
      reference_separation(s.L, s.strain, s.x[i], s.y[i], s.x[j], s.y[j], dx, dy);
      const double r = std::sqrt(dx * dx + dy * dy);
      const double delta = s.radius[i] + s.radius[j] - r;
      if (!(delta > 0.0)) continue;
      const double nx = dx / r, ny = dy / r, tx = -ny, ty = nx;
      // Relative velocity of the pair: peculiar parts plus the affine flow
      // difference gdot dy_ij x (docs/model.md "Boundary conditions").
      const double vx = s.ux[i] - s.ux[j] + gdot * dy, vy = s.uy[i] - s.uy[j];
      const double vn = vx * nx + vy * ny;
      const double vt = vx * tx + vy * ty - (s.radius[i] * s.omega[i] + s.radius[j] * s.omega[j]);
      const double fn = p.kn * delta - p.gamma_n * vn;
      double h = 0.0;
      if (p.friction()) {
        const auto it = xi.find({std::min(s.id[i], s.id[j]), std::max(s.id[i], s.id[j])});
        if (it != xi.end()) h = it->second;
      }
      const double ft = p.friction() ? -p.kt * h : 0.0;
      const double Fx = fn * nx + ft * tx, Fy = fn * ny + ft * ty;  // on i from j
      o.contact.xx += dx * Fx;
      o.contact.xy += dx * Fy;
      o.contact.yx += dy * Fx;
      o.contact.yy += dy * Fy;
      fx[i] += Fx;
      fy[i] += Fy;
      fx[j] -= Fx;
      fy[j] -= Fy;
      tq[i] += -s.radius[i] * ft;
      tq[j] += -s.radius[j] * ft;
      o.gamma_dashpot += p.gamma_n * vn * vn;
      o.stored_energy += 0.5 * p.kn * delta * delta + (p.friction() ? 0.5 * p.kt * h * h : 0.0);
      // Spring energy rates: d(delta)/dt = -v_n; the history grows by v_t.
      add_power(-p.kn * delta * vn);
      if (p.friction()) add_power(p.kt * h * vt);
      ++o.n_contacts;
      o.n_across += std::fabs(s.y[i] - s.y[j]) > 0.5 * s.L;
      ++degree[i];
      ++degree[j];
      contacts.emplace_back(i, j);
    }
  for (int i = 0; i < n; ++i) {
    const double m = M_PI * s.radius[i] * s.radius[i];  // areal density 1
    const double inertia = 0.5 * m * s.radius[i] * s.radius[i];
    const double ux = s.ux[i], uy = s.uy[i], w = s.omega[i];
    o.kinetic.xx += m * ux * ux;
    o.kinetic.xy += m * ux * uy;
    o.kinetic.yx += m * uy * ux;
    o.kinetic.yy += m * uy * uy;
    o.gamma_visc += zeta * (ux * ux + uy * uy);
    o.stored_energy += 0.5 * m * (ux * ux + uy * uy) + 0.5 * inertia * w * w;
    // m du/dt = F - zeta u - m gdot u_y x, I dw/dt = tau (docs/model.md
    // "Equations of motion"), dotted with u and w.
    add_power(ux * fx[i] + uy * fy[i]);
    add_power(-zeta * (ux * ux + uy * uy));
    add_power(-m * gdot * uy * ux);
    if (p.friction()) add_power(w * tq[i]);
  }
  const double area = s.L * s.L;
  for (Tensor2* t : {&o.kinetic, &o.contact}) {
    t->xx /= area;
    t->xy /= area;
    t->yx /= area;
    t->yy /= area;
  }
  o.stress = {o.kinetic.xx + o.contact.xx, o.kinetic.xy + o.contact.xy, o.kinetic.yx + o.contact.yx,
              o.kinetic.yy + o.contact.yy};
  o.gamma = -o.stress.yx * gdot * area;
  o.gamma_fric = o.gamma - o.gamma_visc;
  o.stored_energy_rate = power;
  o.power_scale = scale;
  for (int i = 0; i < n; ++i) o.n_rattlers += degree[i] < 2;
  int nr = 0;
  for (const auto& [i, j] : contacts) nr += degree[i] >= 2 && degree[j] >= 2;
  o.z_nr = n > o.n_rattlers ? 2.0 * nr / (n - o.n_rattlers) : 0.0;
  return o;
}

}  // namespace rheo::oracles
