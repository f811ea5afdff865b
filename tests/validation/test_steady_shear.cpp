// Steady shear of the paper's model (Maiti, Zippelius, Heussinger) at
// phi = 0.80, mu = 1, through the whole runner: the stress sign, the
// macroscopic friction, and the power balance. N = 256, so each case takes
// seconds to tens of seconds (validation label).
#include <catch2/catch.hpp>

#include <cmath>

#include "common/job_json.h"
#include "worker/run/job_runner.h"

using nlohmann::json;
using namespace rheo;

TEST_CASE("sheared forward, the packing carries a positive shear stress and mu_m near the paper's", "[validation]") {
  const JobSpec job = job_from_json(json::parse(R"({
    "phi": 0.80, "rate": 1e-3, "n": 256, "seed": 42,
    "run": {"strain_max": 8.0, "strain_transient_min": 1.0, "rel_error": 0.03}
  })"));
  const Result r = run_job(job);
  REQUIRE((r.status == Status::converged || r.status == Status::budget_exhausted));
  const Estimate& sigma = r.observables.at("sigma");
  const Estimate& mu_m = r.observables.at("mu_m");
  INFO("sigma = " << sigma.mean << " +- " << sigma.stderr_ << ", mu_m = " << mu_m.mean << " +- " << mu_m.stderr_);
  // sigma = -P_yx > 0 for gdot > 0 (docs/model.md), and significantly so.
  CHECK(sigma.mean > 5.0 * sigma.stderr_);
  // The paper reports mu_m = sigma / p = 0.29-0.31 over its flow curves; a
  // 256-disk system at this rate must land in the same range within 0.2-0.5.
  CHECK(mu_m.mean > 0.2);
  CHECK(mu_m.mean < 0.5);
  CHECK(mu_m.stderr_ < 0.03);
  // eta = sigma / gdot.
  CHECK(r.observables.at("eta").mean == Approx(sigma.mean / 1e-3).epsilon(1e-12));
}

TEST_CASE("in steady shear the power put in equals the power dissipated", "[validation]") {
  // Energy balance (docs/model.md "Observables"): in steady state the boundary
  // work sigma gdot L^2 is dissipated by drag, dashpots and sliding, so the
  // closure (Gamma - Gamma_visc - Gamma_slide - Gamma_dashpot) / Gamma is zero
  // up to its statistical error and the integrator's error. With the
  // sliding work booked as the engine books it (worker/engine/contact_law.h)
  // the latter is far below the former at the default dt = 0.05 (measured
  // with this job, closure x 100: 0.19 +- 0.25 at dt 0.05, 0.10 +- 0.38 at
  // 0.025), so the case runs at the default. rate 1e-2 makes 40 strain units
  // cheap.
  const JobSpec job = job_from_json(json::parse(R"({
    "phi": 0.80, "rate": 1e-2, "n": 256, "seed": 42,
    "run": {"strain_max": 40.0, "strain_transient_min": 2.0, "rel_error": 0.001}
  })"));
  const Result r = run_job(job);
  REQUIRE(r.status == Status::budget_exhausted);
  const Estimate& c = r.observables.at("closure");
  INFO("closure = " << c.mean << " +- " << c.stderr_ << " (n_eff " << c.n_eff << ")");
  CHECK(std::fabs(c.mean) < 0.02);
  CHECK(std::fabs(c.mean) <= 2.0 * c.stderr_);
  CHECK(c.stderr_ < 0.01);  // the check above must mean something
  // gamma_fric = gamma_total - gamma_visc (the paper's definition) is what
  // the contacts dissipate: with the balance closed it is slide + dashpot.
  const auto& o = r.observables;
  CHECK(o.at("gamma_fric").mean ==
        Approx(o.at("gamma_slide").mean + o.at("gamma_dashpot").mean).epsilon(0.02));
  CHECK(r.observables.at("sigma").mean > 0.0);
  CHECK(r.observables.at("mu_m").mean > 0.2);
  CHECK(r.observables.at("mu_m").mean < 0.5);
}
