// The stability suite over extreme parameters: rates up to 1e-1,
// phi up to 0.90 (deep in the jammed solid: jamming of this bidisperse 2D
// mixture is near phi = 0.84), mu from 0 to 10, kt/kn from 0 to 1, and dt
// from well below the stability limit to well beyond it.
//
// Expectations:
//  - `pass`:     the result passes the physics checks (stability_checks.h).
//  - `unstable`: dt is beyond the velocity-Verlet limit dt * omega_max < 2;
//                for one contact of two small disks omega_0 = sqrt(k_n/m_eff)
//                = 1.60 (m_eff = pi/8), i.e. dt < 1.25, and a disk held by
//                z contacts has omega up to ~sqrt(z) omega_0, so dt = 1.0
//                (the largest a job may ask for) is beyond the limit in a
//                packing (measured: the blow-up sets in between 0.4 and 0.8).
//                The job must fail fast with status unstable and a reason.
//  - `either`:   near the limit; one of the two, never garbage.
//
// RHEO_STABILITY_LONG=1 runs longer strains and a finer dt scan.
#include <catch2/catch.hpp>

#include <iostream>

#include "stability_checks.h"

namespace {

enum class Expect { pass, unstable, either };

struct Case {
  const char* name;
  rheo::JobSpec job;
  Expect expect;
};

rheo::JobSpec with(rheo::JobSpec j, double mu, double kt, double dt) {
  j.model.mu = mu;
  j.model.kt = kt;
  j.numerics.dt = dt;
  return j;
}

// Strain budgets: long enough at N = 100 that the closure's own statistical
// error is a few % (the instantaneous power input and dissipation differ by
// the change of stored energy, so the closure fluctuates), small enough that
// the quick suite takes well under a minute of one core. The long variant
// multiplies them by 5.
double budget(double rate) {
  const double scale = stability::long_variant() ? 5.0 : 1.0;
  if (rate <= 1e-4) return 3.0 * scale;
  if (rate <= 1e-3) return 20.0 * scale;
  return 100.0 * scale;
}

// The blow-up detector's overlap threshold (numerics.max_overlap, default
// 0.5 R_small) is a proxy for "the integrator went wrong", and physics reaches
// it too: measured with this suite, the prepared packing at phi = 0.90
// already has overlaps up to 0.16 R_small, and the tail of the contact force
// distribution crosses 0.5 R_small within strains of 0.3-70 at phi 0.90,
// rate 0.1 (any phi) and even rate 1e-2 at phi 0.80-0.84 (N = 100). Such a
// job fails cleanly, but for a numerical stability test it hides the
// question asked. The suite therefore sets the threshold to 1.0 R_small (a
// contact overlapping by a whole small radius is beyond the contact law's
// meaning in any case) and checks the default separately as `either`.
rheo::JobSpec job(double phi, double rate) {
  rheo::JobSpec j = stability::base_job(phi, rate, budget(rate));
  j.numerics.max_overlap = 1.0;
  return j;
}

// The lever-arm allowance on |pxy - pyx| / p, bounded in test_torque_balance.cpp.
constexpr double kAntisym = 0.01;

void run_case(const Case& c) {
  INFO(c.name);
  const rheo::Result r = rheo::run_job(c.job);
  INFO(stability::describe(r));
  std::cout << c.name << ": " << stability::describe(r) << "\n";
  switch (c.expect) {
    case Expect::pass:
      CHECK(stability::physics_problems(r, kAntisym) == "");
      break;
    case Expect::unstable:
      CHECK(stability::unstable_problems(r) == "");
      break;
    case Expect::either:
      if (r.status == rheo::Status::unstable)
        CHECK(stability::unstable_problems(r) == "");
      else
        CHECK(stability::physics_problems(r, kAntisym) == "");
      break;
  }
}

}  // namespace

// At rate 0.1 (rate * t_c = 0.2: strongly inertial) collisions at phi >= 0.80
// push single overlaps past a whole small radius within strains of 5-25
// (measured at N = 100: strain 22.7 at phi 0.80, 21.6 at 0.84, 4.5 at 0.90):
// physics outside the contact law's meaning, where a clean `unstable` is the
// right answer. At phi = 0.70 the same rate runs its 100 strain units.
Expect at_high_rate(double phi, double rate) {
  return (rate >= 1e-1 && phi >= 0.80) ? Expect::either : Expect::pass;
}

TEST_CASE("shear rates from 1e-4 to 1e-1 at phi = 0.80 give sound results", "[stability]") {
  for (double rate : {1e-4, 1e-3, 1e-2, 1e-1}) {
    const std::string name = "rate " + std::to_string(rate);
    run_case({name.c_str(), job(0.80, rate), at_high_rate(0.80, rate)});
  }
}

TEST_CASE("packing fractions from 0.70 to 0.90 (deep in the jammed solid) give sound results", "[stability]") {
  for (double phi : {0.70, 0.84, 0.90}) {
    for (double rate : {1e-3, 1e-1}) {
      const std::string name = "phi " + std::to_string(phi) + " rate " + std::to_string(rate);
      run_case({name.c_str(), job(phi, rate), at_high_rate(phi, rate)});
    }
  }
  // The default overlap threshold at phi = 0.90: a clean failure or a sound result.
  rheo::JobSpec strict = job(0.90, 1e-2);
  strict.numerics.max_overlap = rheo::Numerics{}.max_overlap;
  run_case({"phi 0.90 rate 0.01, default max_overlap", strict, Expect::either});
}

TEST_CASE("friction from mu = 0 to 10 and kt/kn from 0 to 1 give sound results", "[stability]") {
  for (double mu : {0.0, 10.0})
    for (double kt : {0.0, 1.0}) {
      const std::string name = "mu " + std::to_string(mu) + " kt " + std::to_string(kt);
      run_case({name.c_str(), with(job(0.80, 1e-2), mu, kt, 0.05), Expect::pass});
    }
  // The stiffest and densest corner: no sliding, tangential springs as stiff
  // as the normal ones, phi = 0.90, the highest rate.
  run_case({"corner: phi 0.90 rate 0.1 mu 10 kt 1", with(job(0.90, 1e-1), 10.0, 1.0, 0.05), Expect::either});
  // At rate 1e-2 the same corner lives on the edge of the 1.0 R_small
  // threshold: one trajectory ran its 100 strain units sound, another (the
  // same job with the auto skin, whose rebuild times reorder the force sums)
  // met a single overlap of 1.05 R_small (a normal force of 0.53 k_n d) at
  // strain 84, the energy audit silent up to there, after which the job
  // ends cleanly `unstable` with the reason. Either outcome is correct;
  // garbage is not.
  run_case({"corner: phi 0.90 rate 0.01 mu 10 kt 1", with(job(0.90, 1e-2), 10.0, 1.0, 0.05), Expect::either});
}

TEST_CASE("dt up to the stability limit gives sound results, beyond it a fast `unstable`", "[stability]") {
  // Measured at phi 0.84, rate 1e-2, N = 100, strain 100: sigma stays within
  // its 1 % error from dt 0.01 to 0.4, the closure grows as ~0.08 dt^2
  // (0.000 at 0.1, 0.005 at 0.2, 0.013 at 0.4), and dt 0.8 blows up.
  for (double dt : {0.01, 0.025, 0.05, 0.1, 0.2, 0.4})
    run_case({("dt " + std::to_string(dt)).c_str(), with(job(0.84, 1e-2), 1.0, 0.5, dt), Expect::pass});
  // Beyond the limit. With the default overlap threshold the blow-up is
  // caught within a strain of 0.3; with the suite's 1.0 R_small a run at
  // dt 0.8 must still fail or stay sound, not come back with a broken power
  // balance (before the engine's energy audit it did: budget_exhausted,
  // closure -6.3, sigma 27 % low; now: unstable, energy_balance, strain 16).
  rheo::JobSpec beyond = with(job(0.84, 1e-2), 1.0, 0.5, 0.8);
  run_case({"dt 0.8", beyond, Expect::either});
  beyond.numerics.max_overlap = rheo::Numerics{}.max_overlap;
  run_case({"dt 0.8, default max_overlap", beyond, Expect::unstable});
  // dt = 1.0 is the largest a job may ask for (docs/job.md: dt in (0, 1]).
  run_case({"dt 1.0", with(job(0.84, 1e-2), 1.0, 0.5, 1.0), Expect::unstable});
  // Beyond the limit in the densest, stiffest packing and at the highest rate.
  run_case({"dt 1.0 at phi 0.90 rate 0.1 kt 1", with(job(0.90, 1e-1), 10.0, 1.0, 1.0), Expect::unstable});
  if (stability::long_variant())
    for (double dt = 0.3; dt <= 1.41; dt += 0.1)
      for (double phi : {0.80, 0.90})
        run_case({("scan dt " + std::to_string(dt) + " phi " + std::to_string(phi)).c_str(),
                  with(job(phi, 1e-2), 1.0, 0.5, dt), Expect::either});
}
