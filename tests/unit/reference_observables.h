#pragma once
// The oracle of the measured observables: an all-pairs O(N^2) evaluation of
// the stress tensor, the contact counts, the drag and dashpot dissipation
// rates and the stored energy, written straight from docs/model.md
// ("Contact forces", "Observables") with the textbook minimum image of
// reference_forces.h and the histories looked up by particle ids. It shares
// no loop, list or contact-law code with measure() and stored_energy().

#include <algorithm>
#include <cmath>
#include <vector>

#include "worker/engine/reference_forces.h"
#include "worker/engine/state.h"

namespace rheo::engine::testing {

struct ReferenceObservables {
  double pxx = 0, pxy = 0, pyx = 0, pyy = 0;
  int n_contacts = 0, n_rattlers = 0;
  double z_nr = 0;
  double gamma_visc = 0, gamma_dashpot = 0;
  double stored_energy = 0;  // kinetic + rotational + normal and tangential springs
};

inline ReferenceObservables reference_observables(const State& s, const ContactParams& p, double zeta,
                                                  const HistoryMap& xi) {
  const int n = s.size();
  ReferenceObservables o;
  double kxx = 0, kxy = 0, kyy = 0;
  for (int i = 0; i < n; ++i) {
    const double m = M_PI * s.radius[i] * s.radius[i];  // areal density 1
    const double inertia = 0.5 * m * s.radius[i] * s.radius[i];
    kxx += m * s.ux[i] * s.ux[i];
    kxy += m * s.ux[i] * s.uy[i];
    kyy += m * s.uy[i] * s.uy[i];
    o.gamma_visc += zeta * (s.ux[i] * s.ux[i] + s.uy[i] * s.uy[i]);
    o.stored_energy += 0.5 * m * (s.ux[i] * s.ux[i] + s.uy[i] * s.uy[i]) + 0.5 * inertia * s.omega[i] * s.omega[i];
  }
  std::vector<int> degree(static_cast<std::size_t>(n), 0);
  std::vector<std::pair<int, int>> contacts;
  double vxx = 0, vxy = 0, vyx = 0, vyy = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      double dx, dy;
      reference_separation(s.L, s.strain, s.x[i], s.y[i], s.x[j], s.y[j], dx, dy);
      const double r = std::sqrt(dx * dx + dy * dy);
      const double delta = s.radius[i] + s.radius[j] - r;
      if (!(delta > 0.0)) continue;
      const double nx = dx / r, ny = dy / r, tx = -ny, ty = nx;
      const double vx = s.ux[i] - s.ux[j] + s.rate * dy, vy = s.uy[i] - s.uy[j];
      const double vn = vx * nx + vy * ny;
      const double fn = p.kn * delta - p.gamma_n * vn;
      double h = 0.0;
      if (p.friction()) {
        const auto it = xi.find({std::min(s.id[i], s.id[j]), std::max(s.id[i], s.id[j])});
        if (it != xi.end()) h = it->second;
      }
      const double ft = -p.kt * h;
      const double Fx = fn * nx + ft * tx, Fy = fn * ny + ft * ty;  // on i from j
      vxx += dx * Fx;
      vxy += dx * Fy;
      vyx += dy * Fx;
      vyy += dy * Fy;
      o.gamma_dashpot += p.gamma_n * vn * vn;
      o.stored_energy += 0.5 * p.kn * delta * delta + 0.5 * p.kt * h * h;
      ++o.n_contacts;
      ++degree[i];
      ++degree[j];
      contacts.emplace_back(i, j);
    }
  const double area = s.L * s.L;
  o.pxx = (kxx + vxx) / area;
  o.pxy = (kxy + vxy) / area;
  o.pyx = (kxy + vyx) / area;
  o.pyy = (kyy + vyy) / area;
  for (int i = 0; i < n; ++i) o.n_rattlers += degree[i] < 2;
  int nr = 0;
  for (const auto& [i, j] : contacts) nr += degree[i] >= 2 && degree[j] >= 2;
  o.z_nr = n > o.n_rattlers ? 2.0 * nr / (n - o.n_rattlers) : 0.0;
  return o;
}

}  // namespace rheo::engine::testing
