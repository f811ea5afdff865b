#pragma once
// The engine's public face: one sheared packing of frictional soft disks
// (docs/model.md). Owns the state (structure of arrays), the neighbour list, the
// contact histories and the integrator. No I/O, no JSON: the runner
// (worker/run/) drives it and turns its samples into estimates.
//
// API contract (shared by the engine, the runner and the analysis):
//  - prepare(): random positions from job.seed, FIRE minimisation of the
//    frictionless normal springs, zero peculiar velocities and histories.
//    Same job and seed -> same bits.
//  - step(): one velocity-Verlet step of dt; allocation-free in steady state.
//  - measure(): instantaneous observables from the current state, computed by a
//    separate pure pass over the contacts (the step does no extra work for
//    them). Does not change the state.
//  - slide_energy(): cumulative energy removed by Coulomb resets and by the
//    tangential springs of contacts that opened (docs/model.md "Coulomb"); the
//    runner differentiates it over a sampling interval to get Gamma_slide.
//  - health(): the blow-up detector (NaN, overlap above max_overlap * R_small,
//    kinetic energy explosion), cheap enough to call every few steps.
//  - save()/restore(): the full state as a versioned, checksummed blob;
//    restore-and-continue gives the same bits as never stopping.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/binary_io.h"
#include "common/blob.h"
#include "common/job_spec.h"
#include "worker/engine/simd_path.h"
#include "worker/geometry/configuration.h"

namespace rheo::engine {

// One instantaneous measurement (docs/model.md "Observables").
struct InstantSample {
  // Stress tensor P_ab = (1/L^2)[sum m u_a u_b + sum_{i<j} r_ij,a F_ij,b].
  double pxx = 0, pxy = 0, pyx = 0, pyy = 0;
  // Contacts.
  int n_contacts = 0;       // pairs with delta > 0
  int n_sliding = 0;        // contacts at the Coulomb cap
  int n_rattlers = 0;       // particles with fewer than 2 contacts
  double z_nr = 0;          // 2 * contacts among non-rattlers / non-rattlers
  // Dissipation rates (instantaneous).
  double gamma_visc = 0;    // zeta sum |u_i|^2
  double gamma_dashpot = 0; // sum gamma_n v_n^2 over contacts
  // Velocities.
  double sum_u2 = 0;        // sum |u_i|^2
  double mean_omega = 0;    // <omega>
  double var_omega = 0;     // <(omega - <omega>)^2>
};

// energy_balance: the engine's running energy audit (docs/model.md) finds
// the boundary work and the dissipation plus stored energy apart by more
// than half the dissipation: the integrator is creating energy (dt beyond
// its stability limit) without a single quantity exploding.
enum class Health { ok, nan, overlap, kinetic_energy, energy_balance };
const char* to_string(Health h);

class Simulation {
 public:
  // Random preparation (see above). Throws std::runtime_error if FIRE fails.
  static Simulation prepare(const JobSpec& job);
  // From a given configuration (init.from_file): positions, radii, L, strain,
  // optional velocities and spins. Histories start at zero.
  static Simulation from_configuration(const JobSpec& job, const Configuration& c);
  // Throws std::runtime_error with the reason on a corrupt or mismatched blob.
  static Simulation restore(const JobSpec& job, const Blob& blob);

  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;
  ~Simulation();

  void step();
  void run(std::int64_t steps);  // step() that many times

  InstantSample measure() const;
  double slide_energy() const;
  // Kinetic (peculiar) + rotational + normal and tangential spring energy.
  double stored_energy() const;
  Health health() const;
  std::string health_detail() const;  // e.g. "max overlap 0.61 R_small at particle 17"
  // The energy audit's imbalance since it (re)started (at the start or the
  // last set_dt): (work - dissipation - change of stored energy) /
  // dissipation, the integrated power balance; NaN before kAuditMin audits.
  double energy_imbalance() const;

  Blob save() const;
  Configuration configuration() const;  // contacts with forces and sliding flags

  int n() const;
  double box() const;                   // L
  double strain() const;                // accumulated, not reduced mod 1
  double time() const;
  std::int64_t steps() const;
  double dt() const;
  // For the halve-dt retry. Restarts the energy audit: its integrals so far
  // belong to the old dt (a run at dt 0.8 is out of balance before the audit
  // judges, and a stable continuation would inherit that).
  void set_dt(double dt);

  // Execution settings, not part of the trajectory: every thread count and
  // every kernel path gives the same bits (docs/model.md "Contact kernel and
  // threads"), so they may change at any step, also after restore().
  // set_threads throws std::invalid_argument outside 1 .. kMaxThreads;
  // set_simd_path if the CPU lacks the path. The default path is RHEO_SIMD or
  // the widest the CPU has (simd_path.h).
  static constexpr int kMaxThreads = 1024;
  void set_threads(int threads);
  int threads() const;
  void set_simd_path(SimdPath p);
  SimdPath simd_path() const;
  // Heap bytes the engine holds for this packing (state, list, scratch).
  std::size_t memory_bytes() const;

  // The engine's inside (worker/engine/simulation_impl.h), for the engine's
  // own tests and benchmark only; everyone else uses the methods above.
  struct Impl;
  Impl& internals() { return *impl_; }
  const Impl& internals() const { return *impl_; }

 private:
  explicit Simulation(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace rheo::engine
