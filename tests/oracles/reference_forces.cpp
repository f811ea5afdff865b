#include "tests/oracles/reference_forces.h"

#include <algorithm>
#include <cmath>

namespace rheo::oracles {

void reference_separation(double L, double strain, double xi, double yi, double xj, double yj,
                          double& dx, double& dy) {
  const double s = (strain - std::floor(strain)) * L;
  dx = xi - xj;
  dy = yi - yj;
  const double k = std::round(dy / L);
  dy -= k * L;
  dx -= k * s;
  dx -= L * std::round(dx / L);
}

ReferenceForces reference_contact_forces(const State& s, const ContactModel& p, const HistoryMap& in,
                                         double hist_dt) {
  const int n = s.size();
  ReferenceForces out;
  out.fx.assign(n, 0.0);
  out.fy.assign(n, 0.0);
  out.torque.assign(n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const auto key = std::make_pair(std::min(s.id[i], s.id[j]), std::max(s.id[i], s.id[j]));
      const auto found = in.find(key);
      const double xi_old = found == in.end() ? 0.0 : found->second;
      double dx, dy;
      reference_separation(s.L, s.strain, s.x[i], s.y[i], s.x[j], s.y[j], dx, dy);
      const double r = std::sqrt(dx * dx + dy * dy);
      const double delta = s.radius[i] + s.radius[j] - r;
      if (delta <= 0.0) {
        if (p.friction()) out.slide_energy += 0.5 * p.kt * xi_old * xi_old;
        continue;
      }
      out.contacts.push_back(key);
      const double nx = dx / r, ny = dy / r;
      const double tx = -ny, ty = nx;
      const double vx = s.ux[i] - s.ux[j] + s.rate * dy;
      const double vy = s.uy[i] - s.uy[j];
      const double vn = vx * nx + vy * ny;
      double fn = p.kn * delta - p.gamma_n * vn;
      double ft = 0.0;
      if (p.friction()) {
        const double vt = vx * tx + vy * ty - (s.radius[i] * s.omega[i] + s.radius[j] * s.omega[j]);
        double xi = xi_old + vt * hist_dt;
        const double cap = p.mu * std::max(fn, 0.0);
        if (std::abs(p.kt * xi) > cap) {
          const double capped = (xi > 0 ? 1.0 : -1.0) * cap / p.kt;
          out.slide_energy += 0.5 * p.kt * (xi_old + capped) * (xi - capped);
          xi = capped;
          out.sliding.push_back(key);
        }
        ft = -p.kt * xi;
        if (xi != 0.0) out.histories[key] = xi;
      }
      out.fx[i] += fn * nx + ft * tx;
      out.fy[i] += fn * ny + ft * ty;
      out.fx[j] -= fn * nx + ft * tx;
      out.fy[j] -= fn * ny + ft * ty;
      out.torque[i] += -s.radius[i] * ft;
      out.torque[j] += -s.radius[j] * ft;
    }
  return out;
}

}  // namespace rheo::oracles
