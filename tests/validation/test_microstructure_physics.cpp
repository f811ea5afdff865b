// Microstructure of a real sheared packing (engine + runner + analysis), the
// paper's qualitative facts at reduced size (Maiti, Zippelius, Heussinger;
// docs/model.md "Observables" and "What the paper reports"):
//  - contacting particles counter-rotate: C_omega(r) is strongly negative in
//    the contact shell r just below 1.0 (small-small contacts, Fig. 12);
//  - rotations correlate over a longer range than velocities
//    (xi_omega ~ 2.3 xi_v in the paper);
//  - above jamming the contact network spans the box: Euler on the torus
//    gives euler_defect = 0 in every sample.
#include <catch2/catch.hpp>

#include <cmath>

#include "worker/run/job_runner.h"

using namespace rheo;

TEST_CASE("sheared frictional packing: counter-rotating contacts, xi_omega > xi_v, Euler") {
  JobSpec job;
  job.phi = 0.80;
  job.rate = 1e-3;
  job.n = 600;
  job.seed = 5;
  job.run.strain_max = 2.0;
  job.run.strain_transient_min = 0.5;
  job.run.analysis_strain = 0.1;
  job.observables = {"flow", "contacts", "correlations", "loops"};
  const Result r = run_job(job);
  REQUIRE((r.status == Status::converged || r.status == Status::budget_exhausted));
  const auto& co = r.functions.at("C_omega");
  bool seen = false;
  for (std::size_t k = 0; k < co.x.size(); ++k)
    if (co.x[k] > 0.9 && co.x[k] < 1.0) {  // bin [0.9, 1.0): contacts of two small disks
      seen = true;
      INFO("C_omega(" << co.x[k] << ") = " << co.value[k] << " +- " << co.err[k]);
      CHECK(co.value[k] < -0.3);
      CHECK(co.value[k] + 3 * co.err[k] < 0.0);
    }
  CHECK(seen);
  const Estimate xv = r.observables.at("xi_v"), xo = r.observables.at("xi_omega");
  INFO("xi_v = " << xv.mean << " +- " << xv.stderr_ << ", xi_omega = " << xo.mean << " +- " << xo.stderr_);
  CHECK(xo.mean - xv.mean > 2 * std::hypot(xv.stderr_, xo.stderr_));
  CHECK(r.observables.at("euler_defect").mean == 0.0);
  CHECK(r.observables.at("euler_defect").stderr_ == 0.0);
  // A disordered packing has 3-loops, but not only 3-loops (that would be a
  // triangular crystal).
  CHECK(r.observables.at("n3").mean > 0.0);
  CHECK(r.observables.at("n3_over_nl").mean < 1.0);
}
