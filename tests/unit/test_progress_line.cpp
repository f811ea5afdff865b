// The progress line of `rheosweep-worker run --progress` (worker/run/
// progress_line.h) and the time texts it shares with the scheduler's status
// (common/duration_text.h); the runner's progress carries the step at which
// the binding budget ends (common/progress.h), recounted when dt changes.
#include <catch2/catch.hpp>

#include <vector>

#include "common/duration_text.h"
#include "runner_fixture.h"
#include "worker/run/progress_line.h"

using namespace rheo;

TEST_CASE("duration_text: seconds, minutes, hours, days at their edges", "[progress]") {
  CHECK(duration_text(0) == "0 s");
  CHECK(duration_text(119.4) == "119 s");
  CHECK(duration_text(120) == "2 min");
  CHECK(duration_text(7199) == "120 min");
  CHECK(duration_text(7200) == "2.0 h");
  CHECK(duration_text(172799) == "48.0 h");
  CHECK(duration_text(172800) == "2.0 days");
}

TEST_CASE("the progress line says when the budget ends at the speed so far", "[progress]") {
  Progress p;
  p.phase = Phase::measuring;
  p.strain = 0.3141;
  p.strain_target = 2.0;
  p.steps = 6282000;
  p.budget_steps = 40000000;
  p.rel_error = 0.1234;
  p.particle_steps_per_s = 7.0e7;
  // (4e7 - 6.282e6) steps x 1e4 particles / 7e7 per s = 4817 s = 80 min.
  CHECK(progress_line(p, 10000) ==
        "measuring strain 0.314 / 2  steps 6282000  rel.err 0.123  7e+07 p-steps/s  budget ends in 80 min");
  p.strain_target = 2000.0;  // no exponent in the target
  p.rel_error = 2.5e-5;
  CHECK(progress_line(p, 10000).find("/ 2000  steps 6282000  rel.err 2.5e-05") != std::string::npos);

  // No time while the speed or the budget is unknown, nor once done.
  p.particle_steps_per_s = 0.0;
  CHECK(progress_line(p, 10000).find("budget") == std::string::npos);
  p.particle_steps_per_s = 7.0e7;
  p.budget_steps = 0;
  CHECK(progress_line(p, 10000).find("budget") == std::string::npos);
  p.budget_steps = 40000000;
  p.phase = Phase::done;
  p.rel_error.reset();
  const std::string done = progress_line(p, 10000);
  CHECK(done.rfind("done      strain", 0) == 0);
  CHECK(done.find("rel.err -") != std::string::npos);
  CHECK(done.find("budget") == std::string::npos);
}

TEST_CASE("the runner's progress carries the binding budget's step", "[progress][runner]") {
  JobSpec job = test::small_job();  // N = 64, strain 5e-4 per step, strain_max 2 = 4000 steps
  job.run.strain_transient_min = 0.0;
  std::vector<Progress> seen;
  RunHooks hooks;
  hooks.progress_interval_s = 0.0;
  hooks.on_progress = [&](const Progress& p) { seen.push_back(p); };
  run_job(job, hooks);
  REQUIRE(seen.size() >= 2);
  CHECK(seen.back().budget_steps == 4000);

  seen.clear();
  job.run.steps_max = 3000;
  run_job(job, hooks);
  REQUIRE(!seen.empty());
  CHECK(seen.back().budget_steps == 3000);
}
