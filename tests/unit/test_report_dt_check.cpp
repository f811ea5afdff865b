// A point run at two timesteps, compared (scheduler/report_dt_check.h): the
// unpaired and paired differences on worked numbers, which points are
// compared with which, and the CSV.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "common/dt_rule.h"
#include "scheduler/report_dt_check.h"
#include "scheduler/report_replicas.h"
#include "tests/unit/report_point_fixture.h"

using namespace rheo;
using namespace rheo::report;

namespace {

Point run(std::uint64_t seed, double dt, double sigma, double err) { return testing::sigma_run(seed, sigma, err, dt); }

}  // namespace

TEST_CASE("dt check: a shift shared by every seed is resolved by the pairs, not by the means", "[replicas][dt]") {
  // Three seeds whose levels scatter by 20 % between seeds (1.0, 1.2, 0.8),
  // each run to 0.5 %, at dt 0.05; at dt 0.1 the same seeds sit 0.02 higher
  // each, and a fourth seed ran at dt 0.1 only.
  std::vector<Point> points = {run(1, 0.05, 1.0, 0.005), run(2, 0.05, 1.2, 0.005), run(3, 0.05, 0.8, 0.005),
                               run(1, 0.1, 1.02, 0.005), run(2, 0.1, 1.22, 0.005), run(3, 0.1, 0.82, 0.005),
                               run(4, 0.1, 1.14, 0.005)};
  const std::vector<Point> pooled = pool_replicas(points);
  REQUIRE(pooled.size() == 2);
  const std::vector<DtCheck> checks = dt_checks(pooled);
  REQUIRE(checks.size() == 1);
  const DtCheck& c = checks.front();
  CHECK(c.point->dt == 0.1);
  CHECK(c.reference->dt == 0.05);
  CHECK(c.observable == "sigma");
  // Unpaired: the pooled means 1.05 (four runs) and 1.0 (three), each with
  // the scatter's error (pool_runs), as independent.
  const Pooled a = pool_runs({{1.02, 0.005, 0}, {1.22, 0.005, 0}, {0.82, 0.005, 0}, {1.14, 0.005, 0}});
  const Pooled b = pool_runs({{1.0, 0.005, 0}, {1.2, 0.005, 0}, {0.8, 0.005, 0}});
  CHECK(c.difference == Approx(0.05));
  CHECK(c.difference_err == Approx(std::hypot(a.estimate.stderr_, 1.05 * b.estimate.stderr_)));
  CHECK(c.difference_err > 0.1);  // the seeds' scatter: +5 % is not resolved
  // Paired over seeds 1 - 3: every difference is 0.02 / 1.0, no scatter, so
  // the error is the pairs' own, sqrt(3 x 2 x 0.005^2) / 3 = 0.41 %.
  CHECK(c.paired == 3);
  CHECK(c.paired_difference == Approx(0.02));
  CHECK(c.paired_err == Approx(std::sqrt(3 * 2 * 0.005 * 0.005) / 3.0));
  CHECK(c.correlation == Approx(1.0));
  CHECK(c.bias_bound == Approx(dt_rule::bias_bound(1e-5, 0.1, ModelParams{})));
}

TEST_CASE("dt check: levels of their own per run, the correlation, too few pairs", "[replicas][dt]") {
  // Levels 1, 2, 3 at the reference and 1, 3, 2 at dt 0.2: r = 0.5
  // (covariance 0.5 over variances 1 and 1, divided alike).
  std::vector<Point> points = {run(1, 0.05, 1.0, 0.1), run(2, 0.05, 2.0, 0.1), run(3, 0.05, 3.0, 0.1),
                               run(1, 0.2, 1.0, 0.1), run(2, 0.2, 3.0, 0.1), run(3, 0.2, 2.0, 0.1)};
  const std::vector<Point> pooled = pool_replicas(points);
  std::vector<DtCheck> checks = dt_checks(pooled);
  REQUIRE(checks.size() == 1);
  CHECK(checks[0].correlation == Approx(0.5));
  CHECK(checks[0].paired_difference == Approx(0.0).margin(1e-15));
  // Two seeds at both dt: a paired difference, no correlation.
  const std::vector<Point> two_pooled = pool_replicas({run(1, 0.05, 1.0, 0.1), run(2, 0.05, 1.1, 0.1),
                                                       run(1, 0.1, 1.05, 0.1), run(2, 0.1, 1.15, 0.1)});
  checks = dt_checks(two_pooled);
  REQUIRE(checks.size() == 1);
  CHECK(checks[0].paired == 2);
  CHECK(checks[0].paired_difference == Approx(0.05 / 1.05));
  CHECK(std::isnan(checks[0].correlation));
  // One run at each dt, other seeds: the means compared, nothing paired.
  const std::vector<Point> single = pool_replicas({run(1, 0.05, 1.0, 0.1), run(2, 0.1, 1.1, 0.1)});
  checks = dt_checks(single);
  REQUIRE(checks.size() == 1);
  CHECK(checks[0].difference == Approx(0.1));
  CHECK(checks[0].difference_err == Approx(std::hypot(0.1, 1.1 * 0.1)));
  CHECK(checks[0].paired == 0);
  CHECK(std::isnan(checks[0].paired_difference));
  CHECK(std::isnan(checks[0].correlation));
}

TEST_CASE("dt check: only the same point at another dt is compared, always with the smallest dt",
          "[replicas][dt]") {
  Point other_mu = run(1, 0.1, 2.0, 0.1);
  other_mu.mu = 0.1;
  Point other_rate = run(1, 0.1, 2.0, 0.1);
  other_rate.rate = 1e-4;
  Point with_p = run(1, 0.2, 1.2, 0.1);
  with_p.observables["p"] = {3.0, 0.1, 50.0};
  const std::vector<Point> pooled =
      pool_replicas({run(1, 0.1, 1.1, 0.1), run(1, 0.05, 1.0, 0.1), with_p, other_mu, other_rate});
  const std::vector<DtCheck> checks = dt_checks(pooled);
  // dt 0.2 and 0.1 against 0.05, largest first; mu 0.1 and rate 1e-4 have
  // no other dt; p is not at the reference.
  REQUIRE(checks.size() == 2);
  CHECK(checks[0].point->dt == 0.2);
  CHECK(checks[1].point->dt == 0.1);
  for (const DtCheck& c : checks) {
    CHECK(c.reference->dt == 0.05);
    CHECK(c.observable == "sigma");
    CHECK(c.paired == 1);
    CHECK(std::isnan(c.paired_difference));
  }
  CHECK(checks[0].difference == Approx(0.2));
  // No point at two dt: no check; another N is another family.
  Point other_n = run(1, 0.05, 1.0, 0.1);
  other_n.n = 1000;
  const std::vector<Point> one_dt = pool_replicas({run(1, 0.1, 1.1, 0.1), run(2, 0.1, 1.0, 0.1), other_mu, other_n});
  CHECK(dt_checks(one_dt).empty());
}

TEST_CASE("dt check: a run whose dt changed is compared with nothing, and a zero reference is not known",
          "[replicas][dt]") {
  // A retry at half the dt (the broker's "retry" note) would otherwise be
  // the smallest dt of the point and the reference of every other run.
  Point retried = run(3, 0.025, 1.0, 0.1);
  retried.notes["retry"] = "attempt 2 at dt 0.025 (dt halved after an unstable run)";
  Point halved = run(4, 0.2, 1.0, 0.1);
  halved.notes["dt_halved"] = "the power balance left its bound";
  const std::vector<Point> pooled =
      pool_replicas({run(1, 0.1, 1.1, 0.1), run(2, 0.1, 1.2, 0.1), run(1, 0.05, 1.0, 0.1), retried, halved});
  std::size_t left_out = 0;
  const std::vector<DtCheck> checks = dt_checks(pooled, &left_out);
  REQUIRE(checks.size() == 1);
  CHECK(checks[0].reference->dt == 0.05);
  CHECK(checks[0].point->dt == 0.1);
  CHECK(checks[0].point->runs.size() == 2);
  CHECK(left_out == 2);  // the retry's point and the halved run's
  // A pooled point with one such run is left out as a whole.
  Point halved_too = run(5, 0.1, 1.0, 0.1);
  halved_too.notes["dt_halved"] = "the power balance left its bound";
  const std::vector<Point> mixed = pool_replicas({run(1, 0.1, 1.1, 0.1), halved_too, run(1, 0.05, 1.0, 0.1)});
  CHECK(dt_checks(mixed, &left_out).empty());
  CHECK(left_out == 1);
  CHECK(dt_changed(retried));
  CHECK_FALSE(dt_changed(run(1, 0.1, 1.1, 0.1)));
  // A reference mean of 0 (an observable that vanishes): no relative difference.
  Point a = run(1, 0.1, 1.0, 0.1), b = run(1, 0.05, 1.0, 0.1), a2 = run(2, 0.1, 1.0, 0.1), b2 = run(2, 0.05, 1.0, 0.1);
  a.observables["rattler_fraction"] = {0.01, 0.001, 10.0};
  a2.observables["rattler_fraction"] = {0.02, 0.001, 10.0};
  b.observables["rattler_fraction"] = b2.observables["rattler_fraction"] = {0.0, 0.0, 10.0};
  const std::vector<Point> zero = pool_replicas({a, a2, b, b2});
  const std::vector<DtCheck> zc = dt_checks(zero);
  REQUIRE(zc.size() == 2);
  const DtCheck& r = zc[0].observable == "rattler_fraction" ? zc[0] : zc[1];
  CHECK(r.observable == "rattler_fraction");
  CHECK(std::isnan(r.difference));
  CHECK(std::isnan(r.difference_err));
  CHECK(std::isnan(r.paired_difference));
  CHECK(dt_checks_csv(zc).find("rattler_fraction,,,2,,,,") != std::string::npos);
}

TEST_CASE("dt_checks.csv: one row per check, empty where not known", "[replicas][dt]") {
  const std::vector<Point> pooled = pool_replicas({run(1, 0.05, 1.0, 0.1), run(2, 0.1, 1.1, 0.1)});
  const std::string csv = dt_checks_csv(dt_checks(pooled));
  const std::string header =
      "phi,rate,n,mu,dt,runs,dt_ref,runs_ref,observable,difference,difference_err,paired,paired_difference,"
      "paired_err,correlation,dt_bias_bound\n";
  REQUIRE(csv.substr(0, header.size()) == header);
  const std::string row = csv.substr(header.size());
  CHECK(row.rfind("0.79,1e-05,2500,1,0.1,1,0.05,1,sigma,", 0) == 0);
  CHECK(row.find(",0,,,,") != std::string::npos);  // nothing paired: no paired figures, no correlation
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 2);
}
