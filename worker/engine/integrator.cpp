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

// The opening half kick with the stored force, drift, wrap, displacement
// bookkeeping; zeroes the force accumulators for the next evaluation. Returns
// max |D|^2. With Close, the previous step's closing half kick (body forces,
// then u += h F / m) is done first in the same sweep: per particle the same
// operations in the same order as the two separate sweeps, so the same bits,
// with one pass over the particle arrays instead of two.
template <bool Spin, bool Close>
double kick_drift(State& s, NeighborList& nl, const Dynamics& d, double h) {
  const int n = s.size();
  const double dt = d.dt, gdot = s.rate, zeta = d.zeta;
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
  const double* __restrict m = s.mass.data();
  const double* __restrict im = s.inv_mass.data();
  const double* __restrict iI = s.inv_inertia.data();
  double max_d2 = 0.0;
  // Each particle's update is independent of the others' and max is exact in
  // any order, so the vectorised sweep has the bits of the scalar one.
#pragma omp simd reduction(max : max_d2)
  for (int i = 0; i < n; ++i) {
    if constexpr (Close) {
      fx[i] += -zeta * ux[i] - m[i] * gdot * uy[i];
      fy[i] += -zeta * uy[i];
      ux[i] += h * fx[i] * im[i];
      uy[i] += h * fy[i] * im[i];
      if constexpr (Spin) w[i] += h * tq[i] * iI[i];
    }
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

double verlet_step(State& s, NeighborList& nl, const Dynamics& d, StepEnds ends) {
  const double h = 0.5 * d.dt;
  const bool spin = d.contact.friction();
  // The closing kick of the previous step uses the previous step's rate; the
  // rate is fixed during a run, so s.rate serves both.
  double max_d2;
  if (ends.close_previous)
    max_d2 = spin ? kick_drift<true, true>(s, nl, d, h) : kick_drift<false, true>(s, nl, d, h);
  else
    max_d2 = spin ? kick_drift<true, false>(s, nl, d, h) : kick_drift<false, false>(s, nl, d, h);
  if (nl.needs_rebuild(max_d2, s.strain)) nl.build(s, sort_due(nl, d));
  const double slide = add_contact_forces(s, nl, d.contact, d.dt);
  if (!ends.leave_open) close_step(s, d);
  ++s.step;
  return slide;
}

void close_step(State& s, const Dynamics& d) {
  const double h = 0.5 * d.dt;
  if (d.contact.friction())
    add_body_forces_and_kick<true>(s, d, h);
  else
    add_body_forces_and_kick<false>(s, d, h);
}

}  // namespace rheo::engine
