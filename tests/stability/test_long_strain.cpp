// Strains of 1000 (docs/model.md "Boundary conditions": accumulate the strain,
// not the offset, so a long run loses no precision).
//
// 1. The geometry repeats every unit of strain: the offset s = strain * L mod
//    L is the same at strain g and g + 1000, so a packing started at strain
//    1000 must follow the trajectory of the same packing started at strain 0.
//    Reducing 1000.x mod 1 costs log2(1000) ~ 10 bits, so the stresses agree
//    to ~1e-12 relative at first; chaos then amplifies the rounding, but the
//    means over a long run must agree within their errors.
// 2. A run of strain 1000 at small N and high rate ends in a steady state
//    that passes the physics checks and agrees with a short run.
#include <catch2/catch.hpp>

#include <iostream>

#include "stability_checks.h"
#include "worker/analysis/steady_state.h"
#include "worker/engine/simulation.h"

namespace {

using rheo::engine::Simulation;

// N = 64 and rate 0.03: 6.7e5 steps for strain 1000. (At rate 0.1 single
// collisions overlap by more than 0.5 R_small within a strain of ~0.5, and by
// a whole small radius within ~20, see test_extremes.cpp; the overlap
// threshold is raised to 1.0 R_small for the same reason as there.)
rheo::JobSpec fast_shear_job() {
  rheo::JobSpec j = stability::base_job(0.80, 0.03, 1000.0);
  j.n = 64;
  j.numerics.max_overlap = 1.0;
  return j;
}

// Shear stress series sampled every `every` steps.
std::vector<double> sigma_series(Simulation& sim, int samples, int every) {
  std::vector<double> s;
  s.reserve(samples);
  for (int k = 0; k < samples; ++k) {
    sim.run(every);
    s.push_back(-sim.measure().pyx);
  }
  return s;
}

}  // namespace

TEST_CASE("a packing at strain 1000 shears like the same packing at strain 0", "[stability]") {
  const rheo::JobSpec job = fast_shear_job();
  Simulation warm = Simulation::prepare(job);
  warm.run(static_cast<std::int64_t>(1.0 / (job.rate * job.numerics.dt)));  // strain 1: out of the prepared state
  rheo::Configuration c0 = warm.configuration();
  rheo::Configuration c1000 = c0;
  c1000.strain = c0.strain + 1000.0;

  Simulation a = Simulation::from_configuration(job, c0);
  Simulation b = Simulation::from_configuration(job, c1000);
  // Same trajectory at first: 20 steps, stresses equal to rounding.
  for (int k = 0; k < 20; ++k) {
    a.step();
    b.step();
    const double sa = a.measure().pyx, sb = b.measure().pyx;
    REQUIRE(sb == Approx(sa).epsilon(1e-9));
  }
  CHECK(b.strain() - a.strain() == Approx(1000.0).epsilon(1e-12));

  // Statistically the same after strain 40 (sample every strain 0.02).
  const int every = static_cast<int>(0.02 / (job.rate * job.numerics.dt) + 0.5);
  const std::vector<double> sa = sigma_series(a, 2000, every);
  const std::vector<double> sb = sigma_series(b, 2000, every);
  const rheo::Estimate ea = rheo::analysis::estimate_mean(sa.data(), sa.size());
  const rheo::Estimate eb = rheo::analysis::estimate_mean(sb.data(), sb.size());
  std::cout << "sigma from strain 0: " << ea.mean << " +- " << ea.stderr_ << ", from strain 1000: " << eb.mean
            << " +- " << eb.stderr_ << "\n";
  CHECK(std::fabs(ea.mean - eb.mean) <= 4 * std::hypot(ea.stderr_, eb.stderr_));
}

TEST_CASE("a run of strain 1000 stays sound and agrees with a short run", "[stability]") {
  rheo::JobSpec long_job = fast_shear_job();
  rheo::JobSpec short_job = long_job;
  short_job.run.strain_max = 50.0;
  short_job.run.strain_transient_min = 10.0;
  const rheo::Result lr = rheo::run_job(long_job);
  const rheo::Result sr = rheo::run_job(short_job);
  std::cout << "strain 1000: " << stability::describe(lr) << "\nstrain 50: " << stability::describe(sr) << "\n";
  INFO(stability::describe(lr));
  CHECK(stability::physics_problems(lr, 0.01) == "");
  CHECK(lr.strain == Approx(1000.0).epsilon(1e-3));
  // The strain is the product of steps and rate * dt, accumulated without drift.
  CHECK(lr.strain == Approx(lr.steps * long_job.rate * long_job.numerics.dt).epsilon(1e-9));
  REQUIRE(sr.observables.count("sigma"));
  REQUIRE(lr.observables.count("sigma"));
  const rheo::Estimate l = lr.observables.at("sigma"), s = sr.observables.at("sigma");
  CHECK(std::fabs(l.mean - s.mean) <= 4 * std::hypot(l.stderr_, s.stderr_));
}
