#include "worker/engine/forces.h"

#include <cmath>

#include "worker/engine/lees_edwards.h"

namespace rheo::engine {
namespace {

template <bool Friction, bool Dashpot>
double contact_loop(State& s, NeighborList& nl, const ContactParams& p, double hist_dt) {
  const int n = s.size();
  const LeesEdwardsBox box(s.L, s.offset());
  const double gdot = s.rate;
  const double* __restrict x = s.x.data();
  const double* __restrict y = s.y.data();
  const double* __restrict ux = s.ux.data();
  const double* __restrict uy = s.uy.data();
  const double* __restrict w = s.omega.data();
  const double* __restrict R = s.radius.data();
  double* __restrict fx = s.fx.data();
  double* __restrict fy = s.fy.data();
  double* __restrict tq = s.torque.data();
  const std::int32_t* __restrict start = nl.start.data();
  const std::int32_t* __restrict partner = nl.partner.data();
  double* __restrict xi = nl.xi.data();
  std::uint8_t* __restrict sliding = nl.sliding.data();
  double slide = 0.0;

  for (int i = 0; i < n; ++i) {
    const double xi_ = x[i], yi = y[i], Ri = R[i];
    double uxi = 0.0, uyi = 0.0, wi = 0.0;
    if constexpr (Friction || Dashpot) {
      uxi = ux[i];
      uyi = uy[i];
    }
    if constexpr (Friction) wi = w[i];
    double fxi = 0.0, fyi = 0.0, ti = 0.0;
    for (int k = start[i]; k < start[i + 1]; ++k) {
      const int j = partner[k];
      double dx = xi_ - x[j], dy = yi - y[j];
      minimum_image(box, dx, dy);
      const double sum_r = Ri + R[j];
      const double r2 = dx * dx + dy * dy;
      if (r2 >= sum_r * sum_r) {
        if constexpr (Friction) {
          if (xi[k] != 0.0) {  // the contact opened: its spring energy is dissipated
            slide += opening_energy(p, xi[k]);
            xi[k] = 0.0;
          }
          sliding[k] = 0;
        }
        continue;
      }
      const double r = std::sqrt(r2);
      const double inv_r = 1.0 / r;
      const double nx = dx * inv_r, ny = dy * inv_r;
      double vn = 0.0, vt = 0.0;
      if constexpr (Friction || Dashpot) {
        // v_ij = u_i - u_j + gdot * dy_ij * x_hat with the minimum-image dy.
        const double vx = uxi - ux[j] + gdot * dy;
        const double vy = uyi - uy[j];
        vn = vx * nx + vy * ny;
        if constexpr (Friction) vt = -vx * ny + vy * nx - (Ri * wi + R[j] * w[j]);
      }
      const ContactForce c =
          contact_force<Friction, Dashpot>(p, sum_r - r, vn, vt, Friction ? xi[k] : 0.0, hist_dt);
      // F on i = fn n + ft t, t = (-n_y, n_x); opposite on j.
      const double Fx = c.fn * nx - c.ft * ny;
      const double Fy = c.fn * ny + c.ft * nx;
      fxi += Fx;
      fyi += Fy;
      fx[j] -= Fx;
      fy[j] -= Fy;
      if constexpr (Friction) {
        xi[k] = c.xi;
        sliding[k] = c.sliding;
        slide += c.slide_energy;
        ti -= Ri * c.ft;        // tau_i = -R_i F_t
        tq[j] -= R[j] * c.ft;   // tau_j = -R_j F_t
      }
    }
    fx[i] += fxi;
    fy[i] += fyi;
    if constexpr (Friction) tq[i] += ti;
  }
  return slide;
}

}  // namespace

double add_contact_forces(State& s, NeighborList& nl, const ContactParams& p, double hist_dt) {
  if (p.friction()) {
    return p.dashpot() ? contact_loop<true, true>(s, nl, p, hist_dt) : contact_loop<true, false>(s, nl, p, hist_dt);
  }
  return p.dashpot() ? contact_loop<false, true>(s, nl, p, hist_dt) : contact_loop<false, false>(s, nl, p, hist_dt);
}

}  // namespace rheo::engine
