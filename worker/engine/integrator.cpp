#include "worker/engine/integrator.h"

#include <algorithm>

#include "worker/engine/forces.h"
#include "worker/engine/lees_edwards.h"

namespace rheo::engine {
namespace {

bool sort_due(const NeighborList& nl, const Dynamics& d) {
  return d.sort_interval > 0 && nl.builds() % d.sort_interval == 0;
}

// Adds drag and the shear term -m gdot u_y x_hat to the contact forces, then
// kicks by h = dt/2. Spins move only when there is friction (torques exist).
template <bool Spin>
void add_body_forces_and_kick(State& s, const Dynamics& d, double h) {
  const int n = s.size();
  const double zeta = d.zeta, gdot = s.rate;
  double* __restrict fx = s.fx.data();
  double* __restrict fy = s.fy.data();
  double* __restrict ux = s.ux.data();
  double* __restrict uy = s.uy.data();
  double* __restrict w = s.omega.data();
  const double* __restrict tq = s.torque.data();
  const double* __restrict m = s.mass.data();
  const double* __restrict im = s.inv_mass.data();
  const double* __restrict iI = s.inv_inertia.data();
#pragma omp simd
  for (int i = 0; i < n; ++i) {
    fx[i] += -zeta * ux[i] - m[i] * gdot * uy[i];
    fy[i] += -zeta * uy[i];
    ux[i] += h * fx[i] * im[i];
    uy[i] += h * fy[i] * im[i];
    if constexpr (Spin) w[i] += h * tq[i] * iI[i];
  }
}

// Half kick with the stored force, drift, wrap, displacement bookkeeping;
// zeroes the force accumulators for the next evaluation. Returns max |D|^2.
// (Doing the previous step's closing kick in this same sweep gives the same
// bits but measured 4-6 % slower, docs/performance.md.)
template <bool Spin>
double kick_drift(State& s, NeighborList& nl, const Dynamics& d, double h) {
  const int n = s.size();
  const double dt = d.dt, gdot = s.rate;
  s.strain += gdot * dt;
  s.time += dt;
  const LeesEdwardsBox box(s.L, s.offset());
  double* __restrict x = s.x.data();
  double* __restrict y = s.y.data();
  double* __restrict fx = s.fx.data();
  double* __restrict fy = s.fy.data();
  double* __restrict tq = s.torque.data();
  double* __restrict ux = s.ux.data();
  double* __restrict uy = s.uy.data();
  double* __restrict w = s.omega.data();
  double* __restrict Dx = nl.disp_x.data();
  double* __restrict Dy = nl.disp_y.data();
  const double* __restrict im = s.inv_mass.data();
  const double* __restrict iI = s.inv_inertia.data();
  // Scalar on purpose: vectorised (the wrap as SSE2 selects) it measured 6 %
  // slower than these well-predicted branches (docs/performance.md).
  double max_d2 = 0.0;
  for (int i = 0; i < n; ++i) {
    ux[i] += h * fx[i] * im[i];
    uy[i] += h * fy[i] * im[i];
    if constexpr (Spin) {
      w[i] += h * tq[i] * iI[i];
      tq[i] = 0.0;
    }
    fx[i] = 0.0;
    fy[i] = 0.0;
    const double ddx = ux[i] * dt, ddy = uy[i] * dt;
    x[i] += ddx + gdot * (y[i] + 0.5 * ddy) * dt;
    y[i] += ddy;
    Dx[i] += ddx;
    Dy[i] += ddy;
    max_d2 = std::max(max_d2, Dx[i] * Dx[i] + Dy[i] * Dy[i]);
    wrap_into_box(box, x[i], y[i]);
  }
  return max_d2;
}

}  // namespace

void compute_forces(State& s, NeighborList& nl, const Dynamics& d) {
  if (static_cast<int>(nl.start.size()) != s.size() + 1) nl.build(s, sort_due(nl, d));
  std::fill(s.fx.begin(), s.fx.end(), 0.0);
  std::fill(s.fy.begin(), s.fy.end(), 0.0);
  std::fill(s.torque.begin(), s.torque.end(), 0.0);
  add_contact_forces(s, nl, d.contact, 0.0);
  for (int i = 0; i < s.size(); ++i) {
    s.fx[i] += -d.zeta * s.ux[i] - s.mass[i] * s.rate * s.uy[i];
    s.fy[i] += -d.zeta * s.uy[i];
  }
}

double verlet_step(State& s, NeighborList& nl, const Dynamics& d) {
  const double h = 0.5 * d.dt;
  const bool spin = d.contact.friction();
  const double max_d2 = spin ? kick_drift<true>(s, nl, d, h) : kick_drift<false>(s, nl, d, h);
  if (nl.needs_rebuild(max_d2, s.strain)) nl.build(s, sort_due(nl, d));
  const double slide = add_contact_forces(s, nl, d.contact, d.dt);
  if (spin)
    add_body_forces_and_kick<true>(s, d, h);
  else
    add_body_forces_and_kick<false>(s, d, h);
  ++s.step;
  return slide;
}

}  // namespace rheo::engine
