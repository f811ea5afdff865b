// The cost budget run.particle_steps_max beside the strain and step budgets
// (docs/job.md): whichever binds first ends the job budget_exhausted, and the
// result's note `budget` names it; a job stopped on request or converged has
// no such note; a resumed job counts the steps of every session.
#include <catch2/catch.hpp>

#include "runner_fixture.h"

using namespace rheo;
using rheo::test::small_job;

TEST_CASE("the budget that binds first ends the job, and the result names it", "[runner][budget]") {
  JobSpec job = small_job();  // N = 64, strain 5e-4 per step, strain_max 2 = 4000 steps
  job.run.strain_transient_min = 0.0;
  Result r = run_job(job);
  CHECK(r.status == Status::budget_exhausted);
  CHECK(r.steps == 4000);
  CHECK(r.notes.at("budget") == "run.strain_max");

  job.run.steps_max = 3000;
  r = run_job(job);
  CHECK(r.steps == 3000);
  CHECK(r.notes.at("budget") == "run.steps_max");

  // 64 x 1000 + 63 particle-steps allow floor(/ 64) = 1000 steps.
  job.run.particle_steps_max = 64 * 1000 + 63;
  r = run_job(job);
  CHECK(r.status == Status::budget_exhausted);
  CHECK(r.steps == 1000);
  CHECK(r.strain == Approx(0.5).epsilon(1e-9));
  CHECK(r.notes.at("budget") == "run.particle_steps_max");
  CHECK(r.reason.empty());

  // Fewer particle-steps than one step's worth still integrate one step.
  job.run.particle_steps_max = 1;
  CHECK(run_job(job).steps == 1);

  // A converged job has no budget note.
  JobSpec loose = small_job();
  loose.run.rel_error = 0.2;
  loose.run.strain_max = 20.0;
  r = run_job(loose);
  REQUIRE(r.status == Status::converged);
  CHECK_FALSE(r.notes.count("budget"));
}

TEST_CASE("the particle-step budget counts every session of a resumed job, same bits", "[runner][budget]") {
  JobSpec job = small_job();
  job.run.particle_steps_max = 64 * 1500;
  const Result whole = run_job(job);
  REQUIRE(whole.steps == 1500);
  Result first;
  const Blob cp = test::interrupted_at(job, 10, nullptr, &first);  // stopped at step 500
  REQUIRE(first.reason == "interrupted");
  CHECK_FALSE(first.notes.count("budget"));
  const Result resumed = run_job(job, {}, &cp);
  CHECK(resumed.steps == 1500);
  CHECK(resumed.notes.at("budget") == "run.particle_steps_max");
  CHECK(test::comparable(resumed) == test::comparable(whole));
}
