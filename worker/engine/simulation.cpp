// Simulation: the engine's public face (simulation.h) over the state, the
// neighbour list and the integrator. Measurement and health checks live in
// measurement.cpp and health.cpp.
#include "worker/engine/simulation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "worker/engine/checkpoint.h"
#include "worker/engine/preparation.h"
#include "worker/engine/simulation_impl.h"
#include "worker/engine/skin_rule.h"
#include "worker/geometry/lees_edwards.h"

namespace rheo::engine {

Dynamics dynamics_from_job(const JobSpec& job) {
  Dynamics d;
  d.contact.kn = job.model.kn;
  d.contact.kt = job.model.kt;
  d.contact.gamma_n = job.model.gamma_n;
  d.contact.mu = job.model.mu;
  d.zeta = job.model.zeta;
  d.dt = job.numerics.dt;
  d.sort_interval = job.numerics.sort_interval;
  return d;
}

Simulation::Impl::Impl(const JobSpec& j, State s)
    : job(j), dyn(dynamics_from_job(j)), st(std::move(s)), nl(verlet_skin(j), kRadiusLarge) {
  exec.simd = default_simd_path();
}

Simulation::Simulation(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;
Simulation::~Simulation() = default;

Simulation Simulation::prepare(const JobSpec& job) {
  auto impl = std::make_unique<Impl>(job, random_state(job));
  const FireReport rep = minimise_fire(impl->st, impl->nl, job.model.kn, job.numerics.fire_ftol,
                                       job.numerics.fire_steps_max, job.numerics.sort_interval);
  // Reaching the iteration cap is accepted when the overlaps are harmless
  // (above jamming max|F| < ftol can take very long); failing to remove the
  // overlaps of the random start is not.
  const double limit = job.numerics.max_overlap * kRadiusSmall;
  if (!std::isfinite(rep.max_force) || (!rep.converged && rep.max_overlap > limit))
    throw std::runtime_error("preparation: FIRE left a max overlap of " + std::to_string(rep.max_overlap) +
                             " after " + std::to_string(rep.iterations) + " iterations (limit " +
                             std::to_string(limit) + ")");
  impl->st.strain = 0.0;
  impl->st.time = 0.0;
  impl->st.step = 0;
  // Shearing starts spatially sorted: FIRE moved particles by up to a
  // diameter since its last sort, and the order decides the cache reuse
  // (about 10 % at N = 10000, docs/performance.md).
  impl->nl.build(impl->st, true);
  impl->nl.clear_histories();
  compute_forces(impl->st, impl->nl, impl->dyn, impl->scratch, impl->exec);
  return Simulation(std::move(impl));
}

Simulation Simulation::from_configuration(const JobSpec& job, const Configuration& c) {
  const int n = c.size();
  if (n != job.n)
    throw std::runtime_error("configuration has " + std::to_string(n) + " particles, job n = " + std::to_string(job.n));
  if (!(c.L > 0.0)) throw std::runtime_error("configuration: box side L must be > 0");
  if (static_cast<int>(c.y.size()) != n || static_cast<int>(c.radius.size()) != n)
    throw std::runtime_error("configuration: x, y and radius must have the same length");
  State s;
  s.resize(n);
  s.L = c.L;
  s.strain = c.strain;
  s.rate = job.rate;
  const bool vel = static_cast<int>(c.ux.size()) == n && static_cast<int>(c.uy.size()) == n;
  const bool spin = static_cast<int>(c.omega.size()) == n;
  for (int i = 0; i < n; ++i) {
    if (!(c.radius[i] > 0.0)) throw std::runtime_error("configuration: radius of particle " + std::to_string(i) + " must be > 0");
    s.id[i] = i;
    s.set_radius(i, c.radius[i]);
    s.x[i] = c.x[i];
    s.y[i] = c.y[i];
    wrap_into_box(LeesEdwardsBox(s.L, s.offset()), s.x[i], s.y[i]);
    if (vel) {
      s.ux[i] = c.ux[i];
      s.uy[i] = c.uy[i];
    }
    if (spin) s.omega[i] = c.omega[i];
  }
  auto impl = std::make_unique<Impl>(job, std::move(s));
  double r_max = 0.0;
  for (double R : c.radius) r_max = std::max(r_max, R);
  impl->nl = NeighborList(verlet_skin(job), std::max(r_max, kRadiusLarge));
  impl->nl.build(impl->st, job.numerics.sort_interval > 0);
  compute_forces(impl->st, impl->nl, impl->dyn, impl->scratch, impl->exec);
  return Simulation(std::move(impl));
}

Simulation Simulation::restore(const JobSpec& job, const Blob& blob) {
  EngineSnapshot snap = read_checkpoint(job, blob);
  auto impl = std::make_unique<Impl>(job, std::move(snap.st));
  impl->nl = std::move(snap.nl);
  impl->slide_energy = snap.slide_energy;
  impl->dyn.dt = snap.dt;
  if (snap.audit.size() != 7) throw std::runtime_error("checkpoint: energy audit of the wrong length");
  auto& a = impl->audit;
  a.samples = static_cast<std::int64_t>(snap.audit[0]);
  a.work = snap.audit[1];
  a.dissipation = snap.audit[2];
  a.stored_first = snap.audit[3];
  a.stored_last = snap.audit[4];
  a.slide_last = snap.audit[5];
  a.time_last = snap.audit[6];
  return Simulation(std::move(impl));
}

Blob Simulation::save() const {
  const auto& a = impl_->audit;
  return write_checkpoint(impl_->job, impl_->st, impl_->nl, impl_->slide_energy, impl_->dyn.dt,
                          {static_cast<double>(a.samples), a.work, a.dissipation, a.stored_first, a.stored_last,
                           a.slide_last, a.time_last});
}

void Simulation::step() { run(1); }

void Simulation::run(std::int64_t steps) {
  // In runs of steps up to each audit (every kAuditInterval steps).
  Impl& m = *impl_;
  while (steps > 0) {
    const std::int64_t to_audit = Impl::kAuditInterval - m.st.step % Impl::kAuditInterval;
    const std::int64_t k = std::min(steps, to_audit);
    verlet_steps(m.st, m.nl, m.dyn, m.scratch, m.exec, k, m.slide_energy);
    steps -= k;
    if (m.st.step % Impl::kAuditInterval == 0) m.audit_energy();
  }
}

double Simulation::slide_energy() const { return impl_->slide_energy; }
int Simulation::n() const { return impl_->st.size(); }
double Simulation::box() const { return impl_->st.L; }
double Simulation::strain() const { return impl_->st.strain; }
double Simulation::time() const { return impl_->st.time; }
std::int64_t Simulation::steps() const { return impl_->st.step; }
double Simulation::dt() const { return impl_->dyn.dt; }
void Simulation::set_threads(int threads) {
  if (threads < 1 || threads > kMaxThreads)
    throw std::invalid_argument("threads: " + std::to_string(threads) + " is outside 1 .. " + std::to_string(kMaxThreads));
  impl_->exec.threads = threads;
}
int Simulation::threads() const { return impl_->exec.threads; }
void Simulation::set_simd_path(SimdPath p) {
  const auto ok = supported_simd_paths();
  if (std::find(ok.begin(), ok.end(), p) == ok.end())
    throw std::invalid_argument(std::string("simd path ") + to_string(p) + " is not supported by this CPU");
  impl_->exec.simd = p;
}
SimdPath Simulation::simd_path() const { return impl_->exec.simd; }

std::size_t Simulation::memory_bytes() const {
  const auto& s = impl_->st;
  const auto& nl = impl_->nl;
  std::size_t b = 0;
  auto add = [&b](const auto& v) { b += v.capacity() * sizeof(v[0]); };
  for (const auto* v : {&s.x, &s.y, &s.ux, &s.uy, &s.omega, &s.fx, &s.fy, &s.torque, &s.radius, &s.mass,
                        &s.inv_mass, &s.inv_inertia, &nl.xi, &nl.disp_x, &nl.disp_y})
    add(*v);
  for (const auto* v : {&s.id, &nl.start, &nl.partner, &nl.owner, &nl.rev_start, &nl.rev_pair}) add(*v);
  add(nl.sliding);
  b += nl.scratch_bytes() + impl_->scratch.pass.bytes() + impl_->scratch.chunk_max.capacity() * sizeof(double) +
       impl_->degree_scratch.capacity() * sizeof(int);
  return b;
}

void Simulation::set_dt(double dt) {
  impl_->dyn.dt = dt;
  impl_->audit = {};
}

}  // namespace rheo::engine
