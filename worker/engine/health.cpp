// The blow-up detector (docs/model.md "Numerical stability"), cheap enough to call
// every few steps: one pass over particles, one over listed pairs.
//  - nan: a non-finite position, velocity, spin or force;
//  - overlap: an overlap above numerics.max_overlap * R_small;
//  - kinetic_energy: a particle with 0.5 m u^2 + 0.5 I w^2 above k_n d^2
//    (d = 1), an energy no sane sheared state gives one particle: at the
//    paper's rates peculiar velocities are ~ gdot * xi << 1;
//  - energy_balance: after at least kAuditMin audits, the integrated boundary
//    work and dissipation plus stored-energy change differ by more than a
//    fifth of the dissipation. A sound run closes this to about 1e-4 - 1e-2
//    (the rectangle-rule sampling adds noise of a few % at N = 100; up to
//    0.03 at dt = 0.6, docs/accuracy.md); a dt beyond the Verlet limit heats
//    the packing numerically and opens it by factors (seen: dissipation 7x
//    the work at dt = 0.8), or by 0.47 at dt = 0.7 and phi = 0.90 with sigma
//    8 % low, while no single particle needs to blow up.
#include <cmath>
#include <sstream>

#include "worker/engine/simulation_impl.h"
#include "worker/geometry/lees_edwards.h"

namespace rheo::engine {

const char* to_string(Health h) {
  switch (h) {
    case Health::ok: return "ok";
    case Health::nan: return "nan";
    case Health::overlap: return "overlap";
    case Health::kinetic_energy: return "kinetic_energy";
    case Health::energy_balance: return "energy_balance";
  }
  return "unknown";
}

namespace {

constexpr std::int64_t kAuditMin = 20;
constexpr double kAuditTolerance = 0.2;

struct Finding {
  Health what = Health::ok;
  int particle = -1;  // original id
  double value = 0.0;
  const char* quantity = "";
};

// NaN until kAuditMin audits have integrated some dissipation.
double audit_imbalance(const Simulation::Impl::EnergyAudit& a) {
  if (a.samples < kAuditMin || !(a.dissipation > 0.0)) return NAN;
  return (a.work - a.dissipation - (a.stored_last - a.stored_first)) / a.dissipation;
}

Finding examine(const Simulation::Impl& m) {
  const State& s = m.st;
  Finding f;
  for (int i = 0; i < s.size(); ++i) {
    const double vals[] = {s.x[i], s.y[i], s.ux[i], s.uy[i], s.omega[i], s.fx[i], s.fy[i], s.torque[i]};
    const char* names[] = {"x", "y", "ux", "uy", "omega", "fx", "fy", "torque"};
    for (int q = 0; q < 8; ++q)
      if (!std::isfinite(vals[q])) return {Health::nan, s.id[i], vals[q], names[q]};
  }
  const double limit = m.job.numerics.max_overlap * kRadiusSmall;
  double max_delta = 0.0;
  int at = -1;
  for_each_overlapping_pair(s, m.nl, [&](int i, int, int, double, double, double r2, double sum_r) {
    const double delta = sum_r - std::sqrt(r2);
    if (delta > max_delta) {
      max_delta = delta;
      at = s.id[i];
    }
  });
  if (max_delta > limit) return {Health::overlap, at, max_delta / kRadiusSmall, "overlap"};
  const double ke_limit = m.dyn.contact.kn * 1.0;  // k_n d^2 with d = 1
  for (int i = 0; i < s.size(); ++i) {
    const double ke = s.kinetic_energy(i);
    if (ke > ke_limit) return {Health::kinetic_energy, s.id[i], ke, "kinetic energy"};
  }
  const double imbalance = audit_imbalance(m.audit);
  if (std::fabs(imbalance) > kAuditTolerance) return {Health::energy_balance, -1, imbalance, "energy balance"};
  return f;
}

}  // namespace

void Simulation::Impl::audit_energy() {
  const AuditTerms m = audit_terms();
  const double stored = m.stored;
  if (audit.samples > 0) {
    const double interval = st.time - audit.time_last;
    const double L2 = st.L * st.L;
    audit.work += -m.pyx * st.rate * L2 * interval;
    audit.dissipation += (m.gamma_visc + m.gamma_dashpot) * interval + (slide_energy - audit.slide_last);
  } else {
    audit.stored_first = stored;
  }
  audit.stored_last = stored;
  audit.slide_last = slide_energy;
  audit.time_last = st.time;
  ++audit.samples;
}

Health Simulation::health() const { return examine(*impl_).what; }

double Simulation::energy_imbalance() const { return audit_imbalance(impl_->audit); }

std::string Simulation::health_detail() const {
  const Finding f = examine(*impl_);
  std::ostringstream os;
  switch (f.what) {
    case Health::ok: return "ok";
    case Health::nan: os << "non-finite " << f.quantity << " at particle " << f.particle; break;
    case Health::overlap: os << "max overlap " << f.value << " R_small at particle " << f.particle
                             << " (limit " << impl_->job.numerics.max_overlap << ")"; break;
    case Health::kinetic_energy: os << "kinetic energy " << f.value << " k_n d^2 at particle " << f.particle
                                    << " (limit 1)"; break;
    case Health::energy_balance: os << "energy balance open by " << f.value
                                    << " of the dissipation (work - dissipation - stored-energy change; limit "
                                    << kAuditTolerance << "): the integrator creates kinetic energy (dt beyond its "
                                    << "stability limit?)"; break;
  }
  os << " at strain " << impl_->st.strain;
  return os.str();
}

}  // namespace rheo::engine
