// The progress line of `rheosweep-worker run --progress` (worker/run/
// progress_line.h) and the time texts it shares with the scheduler's status
// (common/duration_text.h); the runner's progress carries the step at which
// the binding budget ends (common/progress.h), recounted when dt changes, and
// the step at which the error is predicted to reach its target.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "common/duration_text.h"
#include "runner_fixture.h"
#include "worker/run/progress_line.h"

using namespace rheo;

namespace {

// A report in the measuring phase.
Progress measuring(double strain, double strain_target, std::int64_t steps, std::int64_t budget_steps,
                   double rel_error, double particle_steps_per_s) {
  Progress p;
  p.phase = Phase::measuring;
  p.strain = strain;
  p.strain_target = strain_target;
  p.steps = steps;
  p.budget_steps = budget_steps;
  p.rel_error = rel_error;
  p.particle_steps_per_s = particle_steps_per_s;
  return p;
}

// Every progress report of a run of `job`, and its result.
std::vector<Progress> reports_of(const JobSpec& job, Result* result = nullptr) {
  std::vector<Progress> seen;
  RunHooks hooks;
  hooks.progress_interval_s = 0.0;
  hooks.on_progress = [&](const Progress& p) { seen.push_back(p); };
  const Result r = run_job(job, hooks);
  if (result) *result = r;
  return seen;
}

}  // namespace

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
  Progress p = measuring(0.3141, 2.0, 6282000, 40000000, 0.1234, 7.0e7);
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
  std::vector<Progress> seen = reports_of(job);
  REQUIRE(seen.size() >= 2);
  CHECK(seen.back().budget_steps == 4000);

  job.run.steps_max = 3000;
  seen = reports_of(job);
  REQUIRE(!seen.empty());
  CHECK(seen.back().budget_steps == 3000);
}

TEST_CASE("the progress line says when the error reaches the target", "[progress]") {
  Progress p = measuring(38.658, 600.0, 77408650, 1200000000, 0.0581, 7.3e7);
  p.rel_error_target = 0.02;
  // Unknown (0): only the budget.
  CHECK(progress_line(p, 2500) ==
        "measuring strain 38.658 / 600  steps 77408650  rel.err 0.0581  7.3e+07 p-steps/s  budget ends in 10.7 h");
  // (5.77e8 - 7.74e7) steps x 2500 / 7.3e7 per s = 17123 s = 4.8 h.
  p.target_steps = 577408650;
  CHECK(progress_line(p, 2500) ==
        "measuring strain 38.658 / 600  steps 77408650  rel.err 0.0581  7.3e+07 p-steps/s  target 0.02 in ~4.8 h  "
        "budget ends in 10.7 h");
  // On the budget's last step: still within it (a sample there is checked).
  p.target_steps = p.budget_steps;
  CHECK(progress_line(p, 2500).find("  target 0.02 in ~10.7 h  budget ends in 10.7 h") != std::string::npos);
  // Past the budget: said so, without a time.
  p.target_steps = 0;
  p.target_past_budget = true;
  CHECK(progress_line(p, 2500).find("  target 0.02 past the budget  budget ends in 10.7 h") != std::string::npos);
  // A prediction from an earlier check that the run has passed is not shown.
  p.target_past_budget = false;
  p.target_steps = p.steps;
  CHECK(progress_line(p, 2500).find("0.02") == std::string::npos);
}

TEST_CASE("the runner predicts the step its error target is met at", "[progress][runner]") {
  // The prediction is the steady samples so far times (error / target)^2.
  // Its scatter is that of the error estimate: 1 / sqrt(2 (B - 1)) with B
  // batches, 24 % at the floor of 10 (stopping_rule.h), so 0.46 in the log
  // of the samples; every prediction within a factor 2.5 = exp(0.92) is 2
  // sigma at the floor, more as B grows. Over one run the predictions
  // centre a little past its end, at most 1.4x: the rule stops at the first
  // check (every 10 % of the series) at which the fluctuating error is below
  // target, where the prediction follows the mean crossing; and not below
  // 0.8x, which would be a prediction biased low (with the square dropped
  // the medians are 0.46 - 0.76). Targets from the floor (0.03: converged
  // at 2.8x the first prediction's step) to 25x it (0.01); about 2 s in all.
  for (const double target : {0.03, 0.02, 0.015, 0.01}) {
    CAPTURE(target);
    JobSpec job = test::small_job();
    job.run.rel_error = target;
    job.run.strain_max = 400.0;
    Result r;
    const std::vector<Progress> seen = reports_of(job, &r);
    REQUIRE(r.status == Status::converged);
    std::vector<double> ratio;  // each prediction (once) over the step the run ended at
    std::int64_t last = 0;
    CHECK(seen.back().rel_error_target == target);
    for (const Progress& p : seen) {
      CHECK_FALSE(p.target_past_budget);  // 400 strain units are ample for all four
      if (p.target_steps == 0 || p.target_steps == last) continue;
      last = p.target_steps;
      ratio.push_back(static_cast<double>(p.target_steps) / static_cast<double>(r.steps));
    }
    REQUIRE(ratio.size() >= 5);
    CHECK(seen.back().target_steps == 0);  // met: nothing to predict
    for (const double q : ratio) {
      CHECK(q > 0.4);
      CHECK(q < 2.5);
    }
    std::sort(ratio.begin(), ratio.end());
    const double median = ratio[ratio.size() / 2];
    CHECK(median > 0.8);
    CHECK(median < 1.4);
  }
}

TEST_CASE("past the budget, the prediction says so", "[progress][runner]") {
  JobSpec job = test::small_job();
  job.run.strain_max = 10.0;  // the batch floor is met at strain 6.65; 1e-4 is out of reach
  bool predicted = false;
  for (const Progress& p : reports_of(job))
    if (p.target_past_budget) {
      predicted = true;
      CHECK(p.target_steps == 0);
      Progress timed = p;  // a run this short reports no speed (its first second)
      timed.particle_steps_per_s = 1.0e7;
      const bool shown = progress_line(timed, job.n).find("target 0.0001 past the budget") != std::string::npos;
      CHECK(shown == (p.phase != Phase::done));
    }
  CHECK(predicted);
}
