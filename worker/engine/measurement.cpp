// measure(), configuration() and stored_energy(): pure passes over the state
// and the contacts (docs/model.md "Observables"). The step does no work for
// them; they recompute each contact's forces from the current state
// (full-step velocities) and the stored histories with the evaluator of
// contact_law.h, and read the sliding flags of the last force evaluation.
#include <algorithm>
#include <cmath>
#include <vector>

#include "worker/engine/contact_law.h"
#include "worker/engine/simulation_impl.h"
#include "worker/geometry/lees_edwards.h"

namespace rheo::engine {
namespace {

struct ContactView {
  int i, j;      // state indices
  int k;         // pair index in the list
  double dx, dy; // r_ij = r_i - r_j, minimum image
  double delta;  // overlap
  double nx, ny;
  double fn, ft, vn;
  bool sliding;
};

// Calls f(ContactView) for every pair with delta > 0, in list order.
template <class F>
void for_each_contact(const Simulation::Impl& m, F&& f) {
  const State& s = m.st;
  const NeighborList& nl = m.nl;
  const ContactParams& p = m.dyn.contact;
  for_each_overlapping_pair(s, nl, [&](int i, int j, int k, double dx, double dy, double r2, double sum_r) {
    const double r = std::sqrt(r2);
    ContactView c{i, j, k, dx, dy, sum_r - r, dx / r, dy / r, 0.0, 0.0, 0.0, false};
    const double vx = s.ux[i] - s.ux[j] + s.rate * dy;
    const double vy = s.uy[i] - s.uy[j];
    c.vn = vx * c.nx + vy * c.ny;
    // Between steps: F_n from the current velocities, F_t from the stored
    // history (no Coulomb step: it already obeys the cap of the last evaluation).
    c.fn = normal_force(p, c.delta, c.vn);
    if (p.friction()) {
      c.ft = tangential_force(p, nl.xi[k]);
      c.sliding = nl.sliding[k] != 0;
    }
    f(c);
  });
}

}  // namespace

InstantSample Simulation::measure() const {
  const Impl& m = *impl_;
  const State& s = m.st;
  const int n = s.size();
  InstantSample out;
  double kxx = 0, kxy = 0, kyy = 0;
  double sum_w = 0;
  for (int i = 0; i < n; ++i) {
    kxx += s.mass[i] * s.ux[i] * s.ux[i];
    kxy += s.mass[i] * s.ux[i] * s.uy[i];
    kyy += s.mass[i] * s.uy[i] * s.uy[i];
    out.sum_u2 += s.ux[i] * s.ux[i] + s.uy[i] * s.uy[i];
    sum_w += s.omega[i];
  }
  out.mean_omega = sum_w / n;
  for (int i = 0; i < n; ++i) out.var_omega += (s.omega[i] - out.mean_omega) * (s.omega[i] - out.mean_omega);
  out.var_omega /= n;
  out.gamma_visc = m.dyn.zeta * out.sum_u2;

  std::vector<int>& degree = m.degree_scratch;
  degree.assign(static_cast<std::size_t>(n), 0);
  double vxx = 0, vxy = 0, vyx = 0, vyy = 0;
  for_each_contact(m, [&](const ContactView& c) {
    double Fx, Fy;  // on i from j
    pair_force(c.fn, c.ft, c.nx, c.ny, Fx, Fy);
    vxx += c.dx * Fx;
    vxy += c.dx * Fy;
    vyx += c.dy * Fx;
    vyy += c.dy * Fy;
    ++out.n_contacts;
    out.n_sliding += c.sliding;
    out.gamma_dashpot += dashpot_power(m.dyn.contact, c.vn);
    ++degree[c.i];
    ++degree[c.j];
  });
  const double inv_area = 1.0 / (s.L * s.L);
  out.pxx = (kxx + vxx) * inv_area;
  out.pxy = (kxy + vxy) * inv_area;
  out.pyx = (kxy + vyx) * inv_area;
  out.pyy = (kyy + vyy) * inv_area;

  // Rattlers: fewer than 2 contacts (one pass, not iterated; docs/model.md).
  for (int i = 0; i < n; ++i) out.n_rattlers += degree[i] < 2;
  int nr_contacts = 0;
  for_each_contact(m, [&](const ContactView& c) { nr_contacts += degree[c.i] >= 2 && degree[c.j] >= 2; });
  const int non_rattlers = n - out.n_rattlers;
  out.z_nr = non_rattlers > 0 ? 2.0 * nr_contacts / non_rattlers : 0.0;
  return out;
}

Configuration Simulation::configuration() const {
  const Impl& m = *impl_;
  const State& s = m.st;
  const int n = s.size();
  Configuration c;
  c.L = s.L;
  c.strain = s.strain;
  c.rate = s.rate;
  for (auto* v : {&c.x, &c.y, &c.radius, &c.ux, &c.uy, &c.omega}) v->resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int id = s.id[i];
    c.x[id] = s.x[i];
    c.y[id] = s.y[i];
    c.radius[id] = s.radius[i];
    c.ux[id] = s.ux[i];
    c.uy[id] = s.uy[i];
    c.omega[id] = s.omega[i];
  }
  for_each_contact(m, [&](const ContactView& v) {
    // fn and ft are invariant under swapping i and j (n and t both flip).
    Contact k;
    k.i = std::min(s.id[v.i], s.id[v.j]);
    k.j = std::max(s.id[v.i], s.id[v.j]);
    k.fn = v.fn;
    k.ft = v.ft;
    k.sliding = v.sliding;
    c.contacts.push_back(k);
  });
  std::sort(c.contacts.begin(), c.contacts.end(),
            [](const Contact& a, const Contact& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  return c;
}

Simulation::Impl::AuditTerms Simulation::Impl::audit_terms() const {
  const State& s = st;
  const ContactParams& p = dyn.contact;
  double kxy = 0.0, sum_u2 = 0.0, kinetic = 0.0;
  for (int i = 0; i < s.size(); ++i) {
    kxy += s.mass[i] * s.ux[i] * s.uy[i];
    sum_u2 += s.ux[i] * s.ux[i] + s.uy[i] * s.uy[i];
    kinetic += s.kinetic_energy(i);
  }
  double vyx = 0.0, dashpot = 0.0, springs = 0.0;
  for_each_contact(*this, [&](const ContactView& c) {
    double Fx, Fy;
    pair_force(c.fn, c.ft, c.nx, c.ny, Fx, Fy);
    vyx += c.dy * Fx;
    dashpot += dashpot_power(p, c.vn);
    springs += spring_energy(p, c.delta, nl.xi[c.k]);
  });
  AuditTerms a;
  a.pyx = (kxy + vyx) * (1.0 / (s.L * s.L));
  a.gamma_visc = dyn.zeta * sum_u2;
  a.gamma_dashpot = dashpot;
  a.stored = kinetic + springs;
  return a;
}

}  // namespace rheo::engine

namespace rheo::engine {

double Simulation::stored_energy() const {
  const Impl& m = *impl_;
  const State& s = m.st;
  double kinetic = 0.0;
  for (int i = 0; i < s.size(); ++i) kinetic += s.kinetic_energy(i);
  double springs = 0.0;
  const ContactParams& p = m.dyn.contact;
  for_each_overlapping_pair(s, m.nl, [&](int, int, int k, double, double, double r2, double sum_r) {
    springs += spring_energy(p, sum_r - std::sqrt(r2), m.nl.xi[k]);
  });
  return kinetic + springs;
}

}  // namespace rheo::engine
