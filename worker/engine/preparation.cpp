#include "worker/engine/preparation.h"

#include <algorithm>
#include <cmath>

#include "worker/engine/contact_law.h"
#include "worker/geometry/lees_edwards.h"

namespace rheo::engine {

double box_side(int n, double phi) {
  const double area = 0.5 * n * kPi * (kRadiusSmall * kRadiusSmall + kRadiusLarge * kRadiusLarge);
  return std::sqrt(area / phi);
}

State random_state(const JobSpec& job) {
  State s;
  s.resize(job.n);
  s.L = box_side(job.n, job.phi);
  s.rate = job.rate;
  std::mt19937_64 rng(job.seed);
  for (int i = 0; i < job.n; ++i) {
    s.id[i] = i;
    s.set_radius(i, i < job.n / 2 ? kRadiusSmall : kRadiusLarge);
    s.x[i] = uniform01(rng) * s.L;
    s.y[i] = uniform01(rng) * s.L;
  }
  return s;
}

namespace {

// Normal-spring forces (into s.fx, s.fy) and the energy of the listed pairs:
// the contact law's normal spring alone (no dashpot, no friction).
double spring_forces(State& s, const NeighborList& nl, double kn, double& max_overlap) {
  ContactParams springs;
  springs.kn = kn;
  std::fill(s.fx.begin(), s.fx.end(), 0.0);
  std::fill(s.fy.begin(), s.fy.end(), 0.0);
  double energy = 0.0;
  max_overlap = 0.0;
  for_each_overlapping_pair(s, nl, [&](int i, int j, int, double dx, double dy, double r2, double sum_r) {
    const double r = std::sqrt(r2);
    double nx = 1.0, ny = 0.0;  // coincident centres (random start): push apart along x
    if (r > 0.0) {
      nx = dx / r;
      ny = dy / r;
    }
    const double delta = sum_r - r;
    energy += normal_spring_energy(springs, delta);
    max_overlap = std::max(max_overlap, delta);
    const double fn = normal_force<false>(springs, delta, 0.0);
    s.fx[i] += fn * nx;
    s.fy[i] += fn * ny;
    s.fx[j] -= fn * nx;
    s.fy[j] -= fn * ny;
  });
  return energy;
}

}  // namespace

FireReport minimise_fire(State& s, NeighborList& nl, double kn, double ftol, int max_steps, int sort_interval) {
  // FIRE constants: the values recommended by Bitzek et al.; dt in units of
  // sqrt(m / k_n) for unit masses (stable below ~0.5 for z <= 6 contacts).
  const int n_min = 5;
  const double f_inc = 1.1, f_dec = 0.5, alpha0 = 0.1, f_alpha = 0.99;
  const double dt_max = 0.25;
  double dt = 0.05, alpha = alpha0;
  int since_negative = 0;
  const int n = s.size();
  std::fill(s.ux.begin(), s.ux.end(), 0.0);
  std::fill(s.uy.begin(), s.uy.end(), 0.0);
  auto sort_due = [&] { return sort_interval > 0 && nl.builds() % sort_interval == 0; };
  nl.build(s, sort_due());
  FireReport rep;
  double overlap = 0.0;
  double energy = spring_forces(s, nl, kn, overlap);
  const LeesEdwardsBox box(s.L, s.offset());
  for (rep.iterations = 0;; ++rep.iterations) {
    double f2max = 0.0, P = 0.0, v2 = 0.0, f2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double fi2 = s.fx[i] * s.fx[i] + s.fy[i] * s.fy[i];
      f2max = std::max(f2max, fi2);
      f2 += fi2;
      v2 += s.ux[i] * s.ux[i] + s.uy[i] * s.uy[i];
      P += s.fx[i] * s.ux[i] + s.fy[i] * s.uy[i];
    }
    rep.max_force = std::sqrt(f2max);
    rep.energy_per_particle = energy / n;
    rep.max_overlap = overlap;
    if (rep.max_force < ftol || rep.energy_per_particle < 1e-16) {
      rep.converged = true;
      break;
    }
    if (rep.iterations >= max_steps) break;
    if (P > 0.0) {
      const double mix = f2 > 0.0 ? alpha * std::sqrt(v2 / f2) : 0.0;
      for (int i = 0; i < n; ++i) {
        s.ux[i] = (1.0 - alpha) * s.ux[i] + mix * s.fx[i];
        s.uy[i] = (1.0 - alpha) * s.uy[i] + mix * s.fy[i];
      }
      if (++since_negative > n_min) {
        dt = std::min(dt * f_inc, dt_max);
        alpha *= f_alpha;
      }
    } else {
      std::fill(s.ux.begin(), s.ux.end(), 0.0);
      std::fill(s.uy.begin(), s.uy.end(), 0.0);
      dt *= f_dec;
      alpha = alpha0;
      since_negative = 0;
    }
    double max_d2 = 0.0;
    for (int i = 0; i < n; ++i) {
      s.ux[i] += dt * s.fx[i];
      s.uy[i] += dt * s.fy[i];
      const double ddx = dt * s.ux[i], ddy = dt * s.uy[i];
      s.x[i] += ddx;
      s.y[i] += ddy;
      nl.disp_x[i] += ddx;
      nl.disp_y[i] += ddy;
      max_d2 = std::max(max_d2, nl.disp_x[i] * nl.disp_x[i] + nl.disp_y[i] * nl.disp_y[i]);
      wrap_into_box(box, s.x[i], s.y[i]);
    }
    if (nl.needs_rebuild(max_d2, s.strain)) nl.build(s, sort_due());
    energy = spring_forces(s, nl, kn, overlap);
  }
  std::fill(s.ux.begin(), s.ux.end(), 0.0);
  std::fill(s.uy.begin(), s.uy.end(), 0.0);
  std::fill(s.fx.begin(), s.fx.end(), 0.0);
  std::fill(s.fy.begin(), s.fy.end(), 0.0);
  return rep;
}

}  // namespace rheo::engine
