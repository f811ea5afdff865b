// The dt rule of the runner's checkpoint (common/runner_checkpoint.h): a
// checkpoint taken at one dt may be continued by a job that differs from it
// only in numerics.dt (the scheduler's retry with dt halved), and the
// bookkeeping stays right in strain. N = 64, rate 1e-2, dt 0.05: strain 5e-4
// per step, a sample every 20 steps (sample_strain 0.01); each run well under
// a second.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/job_json.h"
#include "common/result_json.h"
#include "tests/unit/runner_fixture.h"
#include "worker/run/job_runner.h"
#include "common/runner_checkpoint.h"

using nlohmann::json;
using namespace rheo;
using rheo::test::comparable;
using rheo::test::interrupted_at;
using rheo::test::small_job;

namespace {

JobSpec at_dt(JobSpec job, double dt) {
  job.numerics.dt = dt;
  return job;
}

// Runs `job` to its end and returns its result and final checkpoint.
Result run_to_end(const JobSpec& job, const Blob* resume, Blob* final_state) {
  RunHooks hooks;
  hooks.on_checkpoint = [&](const Blob& b, const Progress&) { *final_state = b; };
  return run_job(job, hooks, resume);
}

}  // namespace

TEST_CASE("a checkpoint taken at dt continues at dt / 2 with the strain accounting intact", "[runner][dt]") {
  const JobSpec job = small_job();
  const JobSpec halved = at_dt(job, 0.025);
  // Poll 21: after 1050 steps, strain 0.525, in the middle of the sampling
  // interval that ends at step 1060; the samples at steps 20, 40, ..., 1040
  // (52 of them) are in the checkpoint.
  const Blob cp = interrupted_at(job, 21);
  REQUIRE_FALSE(cp.empty());
  const RunnerCheckpoint before = decode_checkpoint(job, cp);
  REQUIRE(before.counters.steps == 1050);
  REQUIRE(before.series.size() == 52);

  Blob final_state;
  const Result r = run_to_end(halved, &cp, &final_state);
  REQUIRE(r.status == Status::budget_exhausted);
  CHECK(r.job.numerics.dt == 0.025);  // the result echoes the dt it ended with
  CHECK(r.notes.count("dt_change") == 1);

  // The budget is in strain: the remaining 1.475 at 2.5e-4 per step.
  const double checkpoint_strain = before.series.strain.back() + 10 * 5e-4;  // 10 steps past the last sample
  const std::int64_t steps_after = r.steps - before.counters.steps;
  CHECK(steps_after == 5900);
  CHECK(r.strain == Approx(checkpoint_strain + static_cast<double>(steps_after) * 1e-2 * 0.025).epsilon(1e-12));
  CHECK(r.strain == Approx(2.0).epsilon(1e-9));

  // The series: the 52 earlier samples as they were, then samples spaced by
  // sample_strain in strain, also across the change (the one due at strain
  // 0.53 still comes at 0.53), 200 in all over strain 2.
  const RunnerCheckpoint after = decode_checkpoint(halved, final_state);
  REQUIRE(after.series.size() == 200);
  for (std::size_t i = 0; i < 52; ++i) {
    INFO("sample " << i);
    CHECK(after.series.strain[i] == before.series.strain[i]);
    CHECK(after.series.pyx[i] == before.series.pyx[i]);
  }
  for (std::size_t i = 52; i < after.series.size(); ++i) {
    INFO("sample " << i);
    CHECK(after.series.strain[i] - after.series.strain[i - 1] == Approx(0.01).epsilon(1e-9));
  }
  // After the change, a sample every 40 steps of dt / 2.
  CHECK(after.series.step[52] == 1050 + 20);
  CHECK(after.series.step[53] - after.series.step[52] == 40);
  CHECK(after.counters.dt == 0.025);
  CHECK(after.counters.samples_at_dt == 52);
  CHECK(after.counters.dt_changes == 1);

  // The steady state is sought only among samples at the new dt, and the
  // error estimate is formed from them.
  CHECK(r.steady_state_strain > checkpoint_strain);
  const Estimate& s = r.observables.at("sigma");
  CHECK(s.mean > 0.0);
  CHECK(s.stderr_ > 0.0);
  CHECK(s.n_eff >= 1.0);
  CHECK(std::stoi(r.notes.at("steady_samples")) <= 200 - 52);
}

TEST_CASE("steps_max counts the steps integrated at every dt", "[runner][dt]") {
  const JobSpec job = small_job();
  JobSpec halved = at_dt(job, 0.025);
  halved.run.steps_max = 3000;  // 1050 at dt, 1950 at dt / 2
  const Blob cp = interrupted_at(job, 21);
  const Result r = run_job(halved, {}, &cp);
  CHECK(r.steps == 3000);
  CHECK(r.strain == Approx(0.525 + 1950 * 2.5e-4).epsilon(1e-9));
}

TEST_CASE("after a change of dt, interruptions and resumes at the new dt give the same bits", "[runner][dt]") {
  const JobSpec job = small_job();
  const JobSpec halved = at_dt(job, 0.025);
  const Blob cp = interrupted_at(job, 21);
  const Result whole = run_job(halved, {}, &cp);
  // Interrupted at poll 7 of the dt / 2 run (350 steps later), resumed.
  const Blob cp2 = interrupted_at(halved, 7, &cp);
  REQUIRE_FALSE(cp2.empty());
  CHECK(decode_checkpoint(halved, cp2).counters.steps == 1050 + 350);
  const Result resumed = run_job(halved, {}, &cp2);
  CHECK(comparable(resumed) == comparable(whole));
}

TEST_CASE("a checkpoint from a job that differs in more than dt is refused, naming the field", "[runner][dt]") {
  const JobSpec job = small_job();
  const Blob cp = interrupted_at(job, 5);

  JobSpec other = at_dt(job, 0.025);
  other.model.mu = 0.5;
  const Result r = run_job(other, {}, &cp);
  CHECK(r.status == Status::invalid);
  CHECK(r.reason.rfind("checkpoint: belongs to another job (model.mu: checkpoint ", 0) == 0);

  other = job;
  other.seed = 6;
  const Result s = run_job(other, {}, &cp);
  CHECK(s.status == Status::invalid);
  CHECK(s.reason.find("seed: checkpoint 5, job 6") != std::string::npos);

  other = at_dt(job, 0.025);
  other.run.sample_strain = 0.02;  // a series with two spacings
  CHECK(run_job(other, {}, &cp).reason.find("run.sample_strain") != std::string::npos);
}

TEST_CASE("a run that blows up hands over its last healthy state, which continues at dt / 2", "[runner][dt]") {
  // docs/accuracy.md: at phi 0.80, N = 100, rate 1e-2 and dt 0.8 (strain
  // 8e-3 per step), with the overlap limit raised to 1.0, the integrator
  // heats the packing until the energy audit stops it at strain 16 (2000
  // steps, the audit's 20th look); dt 0.4 is stable there.
  const JobSpec job = job_from_json(json::parse(R"({
    "phi": 0.80, "rate": 1e-2, "n": 100, "seed": 1,
    "numerics": {"dt": 0.8, "max_overlap": 1.0},
    "run": {"strain_max": 40.0, "strain_transient_min": 1.0, "rel_error": 1e-4, "sample_strain": 0.016}
  })"));
  Blob last_good;
  Progress at_good;
  RunHooks hooks;
  hooks.on_checkpoint = [&](const Blob& b, const Progress& p) {
    last_good = b;
    at_good = p;
  };
  const Result r = run_job(job, hooks);
  REQUIRE(r.status == Status::unstable);
  INFO(r.reason);
  CHECK(r.reason.rfind("energy_balance:", 0) == 0);
  REQUIRE_FALSE(last_good.empty());
  // The state handed over is the last one kept as good: a sample at least
  // 1000 steps (kGoodStateSpacing) after the previous one, taken after its
  // health check passed; its progress says where it is.
  const RunnerCheckpoint good = decode_checkpoint(job, last_good);
  CHECK(at_good.steps == good.counters.steps);
  CHECK(at_good.steps >= 1000);
  CHECK(at_good.steps < r.steps);
  REQUIRE(good.series.size() > 0);
  // Progress counts the job's own strain by its step accounting, the series
  // the engine's strain clock: for a fresh start the same number up to the
  // rounding of the two sums.
  CHECK(at_good.strain == Approx(good.series.strain.back()).epsilon(1e-12));

  // Continued at dt 0.4 it runs to the budget, strain 40 at 4e-3 per step.
  const JobSpec halved = at_dt(job, 0.4);
  const Result retry = run_job(halved, {}, &last_good);
  INFO(retry.reason);
  REQUIRE(retry.status == Status::budget_exhausted);
  CHECK(retry.strain == Approx(40.0).epsilon(1e-9));
  CHECK(retry.steps == good.counters.steps + std::llround((40.0 - at_good.strain) / 4e-3));
  CHECK(retry.steady_state_strain > at_good.strain);
  // Its steady state is that of a fresh run at dt 0.4, within 4 combined
  // standard errors: the heated state it started from is left behind in the
  // transient, and no sample taken at dt 0.8 enters the estimate.
  const Result fresh = run_job(halved);
  REQUIRE(fresh.status == Status::budget_exhausted);
  const Estimate &a = retry.observables.at("sigma"), &b = fresh.observables.at("sigma");
  CHECK(std::fabs(a.mean - b.mean) < 4.0 * std::hypot(a.stderr_, b.stderr_));
}
