// The dt rule (common/dt_rule.h): `numerics.dt: "auto"` picks dt from the
// error target by the bias law of docs/accuracy.md, stores it as a number,
// and the run halves dt when its power balance leaves the bound the target
// allows (worker/run/job_runner.cpp).
#include <catch2/catch.hpp>

#include <cmath>

#include "common/dt_rule.h"
#include "common/job_json.h"
#include "tests/unit/runner_fixture.h"
#include "worker/run/job_runner.h"
#include "common/runner_checkpoint.h"

using nlohmann::json;
using namespace rheo;

namespace {

JobSpec parse(const char* text) { return job_from_json(json::parse(text)); }

}  // namespace

TEST_CASE("the binary contact time of two small disks", "[dt_rule]") {
  // m_eff = pi / 8, k_n = 1, gamma_n = 0.1: pi / sqrt(8 / pi - (0.4 / pi)^2)
  // = 1.9750 (docs/accuracy.md); without the dashpot pi / sqrt(8 / pi) = 1.969.
  CHECK(dt_rule::contact_time(ModelParams{}) == Approx(1.9750).epsilon(1e-4));
  ModelParams undamped;
  undamped.gamma_n = 0.0;
  CHECK(dt_rule::contact_time(undamped) == Approx(M_PI / std::sqrt(8.0 / M_PI)).epsilon(1e-12));
  // A stiffer spring: t_c scales as k_n^-1/2 (undamped), 4 k_n halves it.
  undamped.kn = 4.0;
  CHECK(dt_rule::contact_time(undamped) == Approx(0.5 * M_PI / std::sqrt(8.0 / M_PI)).epsilon(1e-12));
}

TEST_CASE("dt auto is the largest dt whose bias bound stays below a quarter of the target", "[dt_rule]") {
  const double tc = dt_rule::contact_time(ModelParams{});
  // 2 %: B (dt / t_c)^q = 0.25 * 0.02, so dt / t_c = (0.005 / B)^(1/q).
  JobSpec job = parse(R"({"phi": 0.8, "rate": 1e-5, "numerics": {"dt": "auto"}, "run": {"rel_error": 0.02}})");
  const double x2 = std::pow(0.25 * 0.02 / dt_rule::bias_coefficient(1e-5), 1.0 / dt_rule::kBiasOrder);
  CHECK(job.numerics.dt_auto);
  CHECK(job.numerics.dt == Approx(tc * x2).epsilon(1e-12));
  // The bias bound at that dt is the allowance.
  CHECK(dt_rule::bias_coefficient(1e-5) * std::pow(job.numerics.dt / tc, dt_rule::kBiasOrder) ==
        Approx(0.005).epsilon(1e-9));
  // The law measured at rate 1e-5 (2.006 dt^2 at its 2-sigma bound,
  // docs/accuracy.md) puts the 2 % choice there at the fixed default dt
  // 0.05: sqrt(0.005 / 2.006) = 0.0499; at 1e-3 and above (0.153 dt^2) at
  // 0.181, and at 1e-4 too: its 32 seeds bound the bias by 0.143 dt^2, less
  // than 1e-3's, and a lower rate never gets a smaller bound.
  CHECK(job.numerics.dt == Approx(0.0499).epsilon(0.01));
  const auto at_rate = [](double rate, double rel_error) {
    JobSpec j;
    j.phi = 0.8;
    j.rate = rate;
    j.run.rel_error = rel_error;
    return dt_rule::auto_dt(j);
  };
  CHECK(at_rate(1e-3, 0.02) == Approx(0.181).epsilon(0.01));
  CHECK(at_rate(1e-4, 0.02) == at_rate(1e-3, 0.02));
  // The bound never falls with the rate, so dt never grows as it falls.
  for (double r = 1e-7; r < 1e-1; r *= 1.2) {
    INFO("rate " << r);
    CHECK(dt_rule::bias_coefficient(r) >= dt_rule::bias_coefficient(1.2 * r));
  }
  CHECK(at_rate(1e-2, 0.02) == at_rate(1e-3, 0.02));
  // Between two measured rates a job gets the lower rate's (larger) bound;
  // below the lowest, the lowest's; rate 0 too.
  CHECK(at_rate(3e-5, 0.02) == at_rate(1e-5, 0.02));
  CHECK(at_rate(3e-4, 0.02) == at_rate(1e-4, 0.02));
  CHECK(at_rate(3e-6, 0.02) == at_rate(1e-6, 0.02));
  CHECK(at_rate(1e-7, 0.02) == at_rate(1e-6, 0.02));
  CHECK(at_rate(0.0, 0.02) == at_rate(1e-6, 0.02));
  // At 1e-6 the bound (2.22 dt^2, the paired scatter of six short runs) is
  // looser than at 1e-5, so the 2 % choice falls just below the default:
  // sqrt(0.005 / 2.22) = 0.0475.
  CHECK(at_rate(1e-6, 0.02) == Approx(0.0475).epsilon(0.01));
  CHECK(at_rate(1e-6, 0.02) < at_rate(1e-5, 0.02));
  // A looser target gets a larger dt (10 % at 1e-5: sqrt(0.025 / 2.006) =
  // 0.112), a very loose one never passes t_c / 10; a very tight one never
  // goes below t_c / 200.
  CHECK(at_rate(1e-5, 0.1) == Approx(0.1116).epsilon(0.01));
  CHECK(at_rate(1e-5, 0.5) == Approx(0.1 * tc).epsilon(1e-12));
  CHECK(at_rate(1e-3, 0.05) == Approx(0.1 * tc).epsilon(1e-12));
  CHECK(at_rate(1e-5, 1e-6) == Approx(0.005 * tc).epsilon(1e-12));
  // The rule is in units of t_c: four times k_n (and twice gamma_n, so the
  // damping ratio stays) halves t_c and so dt.
  const JobSpec stiff = parse(
      R"({"phi": 0.8, "rate": 1e-4, "model": {"kn": 4.0, "gamma_n": 0.2}, "numerics": {"dt": "auto"}})");
  const JobSpec soft = parse(R"({"phi": 0.8, "rate": 1e-4, "numerics": {"dt": "auto"}})");
  CHECK(stiff.numerics.dt == Approx(0.5 * soft.numerics.dt).epsilon(1e-12));
}

TEST_CASE("a job with dt auto is stored with its dt as a number", "[dt_rule]") {
  const JobSpec job = parse(R"({"phi": 0.8, "rate": 1e-4, "numerics": {"dt": "auto"}})");
  const json canonical = job_to_json(job);
  REQUIRE(canonical["numerics"]["dt"].is_number());
  CHECK(canonical["numerics"]["dt"].get<double>() == job.numerics.dt);
  CHECK(canonical["numerics"]["dt_auto"] == true);
  // Read back, the stored form is the same job: dt is not chosen again (a
  // later binary with another law keeps the stored job's dt).
  const JobSpec again = job_from_json(canonical);
  CHECK(job_to_json(again) == canonical);
  // A job without the rule has no dt_auto key at all: its canonical form,
  // and so its identity, is what it was before the rule existed.
  const json plain = job_to_json(parse(R"({"phi": 0.8, "rate": 1e-4})"));
  CHECK_FALSE(plain["numerics"].contains("dt_auto"));
  // Bad input names the field and what it may be.
  try {
    parse(R"({"phi": 0.8, "rate": 1e-4, "numerics": {"dt": "fast"}})");
    FAIL("accepted dt \"fast\"");
  } catch (const JobError& e) {
    CHECK_THAT(e.what(), Catch::Contains("job.numerics.dt") && Catch::Contains("\"auto\" or a number"));
  }
}

namespace {

// N = 256 at phi 0.80, rate 1e-2 and dt 0.6 (t_c / 3.3, the end of the
// usable range): the closure there is 0.027 (docs/accuracy.md, the long
// stability variant, N = 100), far above the bound 0.25 * 1 % = 0.0025 of a
// 1 % target; it falls as dt^1.5 (0.008 at dt 0.3, 0.003 at 0.15). Strain 60
// at 6e-3 per step: 10^4 steps at dt 0.6, a second or two in all. Overlaps
// reach 0.5 R_small at this rate (docs/job.md `max_overlap`).
JobSpec open_closure_job(bool rule) {
  JobSpec job = rheo::test::small_job();
  job.n = 256;
  job.seed = 3;
  job.numerics.dt = 0.6;
  job.numerics.dt_auto = rule;
  job.numerics.max_overlap = 1.0;
  job.run.strain_max = 60.0;
  job.run.strain_transient_min = 2.0;
  job.run.rel_error = 0.01;
  job.observables = {"flow", "dissipation"};
  return job;
}

}  // namespace

TEST_CASE("the power balance halves dt when it leaves its bound, and a resume keeps the halved dt", "[dt_rule][runner]") {
  // Without the rule the run stays at dt 0.6, and its closure is outside the
  // bound by more than two of its errors: the condition the rule acts on.
  const JobSpec fixed = open_closure_job(false);
  const Result at_fixed = run_job(fixed);
  REQUIRE(at_fixed.observables.count("closure") == 1);
  const Estimate c0 = at_fixed.observables.at("closure");
  INFO("closure at dt 0.6: " << c0.mean << " +- " << c0.stderr_);
  CHECK(std::fabs(c0.mean) - 2.0 * c0.stderr_ > 0.0025);
  CHECK(at_fixed.notes.count("dt_halved") == 0);

  // With it, the run halves dt and ends with a closure the bound allows.
  const JobSpec job = open_closure_job(true);
  Blob final_blob;
  RunHooks hooks;
  hooks.on_checkpoint = [&](const Blob& b, const Progress&) { final_blob = b; };
  const Result r = run_job(job, hooks);
  REQUIRE(r.notes.count("dt_halved") == 1);
  INFO(r.notes.at("dt_halved"));
  CHECK(r.job.numerics.dt == 0.6);  // the result echoes the job as leased
  const RunnerCheckpoint end = decode_checkpoint(job, final_blob);
  CHECK(end.counters.dt < 0.6);
  CHECK(end.counters.dt >= 0.6 / 16);
  REQUIRE(r.observables.count("closure") == 1);
  const Estimate c1 = r.observables.at("closure");
  INFO("closure at dt " << end.counters.dt << ": " << c1.mean << " +- " << c1.stderr_);
  CHECK(std::fabs(c1.mean) - 2.0 * c1.stderr_ <= 0.0025);
  // The estimates come from the samples at the final dt only.
  CHECK(r.steady_state_strain > end.counters.segment_strain);

  // Interrupted after the halving and resumed, the run keeps the halved dt
  // and gives the bits of the run never stopped.
  const std::int64_t polls = end.counters.segment_step / 50 + 10;  // should_stop is polled every 50 steps
  Result first;
  const Blob cp = rheo::test::interrupted_at(job, static_cast<int>(polls), nullptr, &first);
  REQUIRE(first.reason == "interrupted");
  REQUIRE(decode_checkpoint(job, cp).counters.dt == end.counters.dt);
  const Result resumed = run_job(job, {}, &cp);
  CHECK(rheo::test::comparable(resumed) == rheo::test::comparable(r));
}
