// The forecast of a point's pooled sigma error (scheduler/plan_pooled.h):
// the expected error at k runs on worked numbers, the fewest runs for a
// target, and which stored runs and planned seeds count.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/stopping_rule.h"
#include "common/student_t.h"
#include "scheduler/plan_pooled.h"
#include "scheduler/report_replicas.h"
#include "tests/unit/report_point_fixture.h"

using namespace rheo;

namespace {

double t_factor(int dof) { return student_t_quantile(0.5 * (1.0 + stopping::kErrorConfidence), dof); }

report::Point run(std::uint64_t seed, double sigma, double rel_err, double dt = 0.1) {
  return report::testing::sigma_run(seed, sigma, rel_err * sigma, dt);
}

JobSpec job(std::uint64_t seed, double dt = 0.1) {
  JobSpec j;
  j.phi = 0.79;
  j.rate = 1e-5;
  j.n = 2500;
  j.seed = seed;
  j.numerics.dt = dt;
  return j;
}

}  // namespace

TEST_CASE("pooled error at k runs: the larger of the own error and the t-scaled scatter over sqrt(k)", "[plan][pooled]") {
  // The 42 runs at (0.79, 1e-5): scatter 14.8 %, own 9 %. At 42 runs the
  // external error rules, t_41 x 14.8 % / sqrt(42).
  CHECK(pooled_error_at(0.148, 0.09, 42) == Approx(t_factor(41) * 0.148 / std::sqrt(42.0)));
  CHECK(pooled_error_at(0.148, 0.09, 42) == Approx(0.0230).epsilon(0.01));
  // Runs that agree (scatter below their own error): the internal one.
  CHECK(pooled_error_at(0.05, 0.09, 9) == Approx(0.03));
  CHECK(pooled_error_at(0.3, 0.09, 1) == Approx(0.09));  // one run is its own error
  // The fewest runs for 2 %: k passes, k - 1 does not.
  const int k = runs_for(0.148, 0.09, 0.02);
  CHECK(pooled_error_at(0.148, 0.09, k) <= 0.02);
  CHECK(pooled_error_at(0.148, 0.09, k - 1) > 0.02);
  CHECK(k == Approx(56).margin(1));  // (t 14.8 / 2)^2 with t near 1.01
  CHECK(runs_for(0.01, 0.01, 0.5) == 2);
  CHECK(runs_for(0.5, 0.5, 1e-4) == 0);  // beyond kMaxForecastRuns
}

TEST_CASE("pooled forecast: the stored runs of a planned point and the new seeds", "[plan][pooled]") {
  // Three stored runs at dt 0.1, levels 0.9, 1.0, 1.1 (scatter 0.1), 5 %
  // each; one stored run at dt 0.05 (too few for a scatter).
  const std::vector<report::Point> pooled =
      report::pool_replicas({run(1, 0.9, 0.05), run(2, 1.0, 0.05), run(3, 1.1, 0.05), run(1, 1.0, 0.05, 0.05)});
  // Planned: seeds 1 - 6 at dt 0.1 (three new, of which seed 6 was cancelled
  // in the store and does not run again), seed 5 twice, seed 9 at dt 0.05.
  const std::vector<JobSpec> planned = {job(1), job(2), job(3), job(4), job(5), job(5), job(6), job(9, 0.05)};
  const std::vector<bool> will_run = {true, true, true, true, true, true, false, true};
  const std::vector<PooledForecast> f = forecast_pooled(pooled, planned, will_run, 0.02);
  REQUIRE(f.size() == 1);
  CHECK(f[0].point->dt == 0.1);
  CHECK(f[0].stored == 3);
  CHECK(f[0].planned == 2);
  CHECK(f[0].scatter == Approx(0.1));
  // The rms error over the mean: sqrt((0.045^2 + 0.05^2 + 0.055^2) / 3).
  CHECK(f[0].own == Approx(std::sqrt((0.045 * 0.045 + 0.05 * 0.05 + 0.055 * 0.055) / 3.0)));
  // Now: the report's pooled error of the three, t_2 x sd 0.1 / sqrt(3)
  // against the internal sqrt(sum e^2) / 3.
  CHECK(f[0].now == Approx(t_factor(2) * 0.1 / std::sqrt(3.0)));
  CHECK(f[0].forecast == Approx(pooled_error_at(f[0].scatter, f[0].own, 5)));
  CHECK(f[0].forecast < f[0].now);
  CHECK(f[0].needed == runs_for(f[0].scatter, f[0].own, 0.02));
  // No target: nothing needed; a plan elsewhere: no forecast.
  CHECK(forecast_pooled(pooled, planned, will_run, 0.0)[0].needed == 0);
  JobSpec elsewhere = job(7);
  elsewhere.rate = 1e-4;
  CHECK(forecast_pooled(pooled, {elsewhere}, {true}, 0.02).empty());
}

TEST_CASE("pooled forecast: with no new seeds it is the report's pooled error, whichever error rules",
          "[plan][pooled]") {
  // Runs that agree at level 1 with errors 1 %, 1 % and 10 %: the internal
  // error rules, sqrt(0.0001 + 0.0001 + 0.01) / 3 = 3.37 %, and a forecast
  // at the same three runs must say the same.
  const std::vector<report::Point> agree =
      report::pool_replicas({run(1, 1.0, 0.01), run(2, 1.0, 0.01), run(3, 1.0, 0.10)});
  std::vector<PooledForecast> f = forecast_pooled(agree, {job(1)}, {true}, 0.0);
  REQUIRE(f.size() == 1);
  CHECK(f[0].planned == 0);
  CHECK(f[0].now == Approx(std::sqrt(0.0102) / 3.0));
  CHECK(f[0].forecast == Approx(f[0].now));
  // Runs that scatter: the external error rules, and again forecast == now.
  const std::vector<report::Point> scatter =
      report::pool_replicas({run(1, 0.8, 0.01), run(2, 1.0, 0.02), run(3, 1.3, 0.01), run(4, 1.1, 0.03)});
  f = forecast_pooled(scatter, {job(2)}, {true}, 0.0);
  REQUIRE(f.size() == 1);
  CHECK(f[0].now > f[0].own / 2.0);  // the scatter's
  CHECK(f[0].forecast == Approx(f[0].now));
  // A point whose runs have no positive mean is not forecast.
  const std::vector<report::Point> zero = report::pool_replicas({run(1, 0.0, 0.1), run(2, 0.0, 0.1)});
  CHECK(forecast_pooled(zero, {job(3)}, {true}, 0.02).empty());
}
