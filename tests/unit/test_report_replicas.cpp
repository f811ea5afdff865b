// Independent runs of one point pooled (scheduler/report_replicas.h): the
// arithmetic on worked numbers, the grouping (which runs pool, which do
// not, one trajectory counted once), and the coverage of the pooled error
// bar over many simulated sets of runs whose levels scatter beyond their own
// error bars, as the runs at phi 0.79, rate 1e-5 do (docs/accuracy.md).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "common/dt_rule.h"
#include "common/stopping_rule.h"
#include "common/student_t.h"
#include "scheduler/report_format.h"
#include "scheduler/report_replicas.h"
#include "tests/unit/report_point_fixture.h"

using namespace rheo;
using namespace rheo::report;

namespace {

Point run(std::uint64_t seed, double sigma, double err, const std::string& id, double dt = 0.05) {
  return testing::sigma_run(seed, sigma, err, dt, id);
}

}  // namespace

TEST_CASE("pooling two and three runs: mean, both errors, chi2 and its p-value", "[replicas]") {
  // The Student-t factor of the external error at k - 1 dof, for mean +-
  // error to cover the truth with the runs' own 0.6827.
  const auto t = [](int dof) { return student_t_quantile(0.5 * (1.0 + stopping::kErrorConfidence), dof); };
  CHECK(t(1) == Approx(1.8373).epsilon(1e-4));  // tan(pi (0.84134 - 1/2)), the Cauchy quantile
  // Two runs 1.0 +- 0.1 and 1.4 +- 0.1: mean 1.2; internal sqrt(0.02) / 2 =
  // 0.0707; external t(1) x sd 0.2828 / sqrt(2) = 1.837 x 0.2; chi2 = 2 (0.2
  // / 0.1)^2 = 8 on one dof, p = erfc(sqrt(4)) = 0.00468.
  const Pooled two = pool_runs({{1.0, 0.1, 10.0}, {1.4, 0.1, 30.0}});
  CHECK(two.estimate.mean == Approx(1.2));
  CHECK(two.internal == Approx(std::sqrt(0.02) / 2.0));
  CHECK(two.external == Approx(t(1) * 0.2));
  CHECK(two.estimate.stderr_ == Approx(t(1) * 0.2));
  CHECK(two.estimate.n_eff == 40.0);
  CHECK(two.chi2 == Approx(8.0));
  CHECK(two.dof == 1);
  CHECK(two.p_value == Approx(std::erfc(2.0)).epsilon(1e-10));
  CHECK(two.disagree());
  // Three runs that agree: the error is the internal one (0.05 against the
  // external 1.32 x 0.05 / sqrt(3) = 0.038), chi2 about the weighted mean
  // (1 / e^2 weights 4, 1, 1: m_w = 1.0), p = exp(-chi2 / 2) at two dof.
  const Pooled three = pool_runs({{1.0, 0.05, 1.0}, {1.05, 0.1, 1.0}, {0.95, 0.1, 1.0}});
  CHECK(three.estimate.mean == Approx(1.0));
  CHECK(three.internal == Approx(std::sqrt(0.0025 + 0.01 + 0.01) / 3.0));
  CHECK(three.external == Approx(t(2) * 0.05 / std::sqrt(3.0)));
  CHECK(three.estimate.stderr_ == Approx(three.internal));
  CHECK(three.chi2 == Approx(0.25 + 0.25));
  CHECK(three.p_value == Approx(std::exp(-0.25)));
  CHECK_FALSE(three.disagree());
  // One run is itself, with no check.
  const Pooled one = pool_runs({{2.0, 0.3, 7.0}});
  CHECK(one.estimate.mean == 2.0);
  CHECK(one.estimate.stderr_ == 0.3);
  CHECK(one.dof == 0);
  CHECK(std::isnan(one.chi2));
  CHECK(std::isnan(one.p_value));
  CHECK_FALSE(one.disagree());
  // A run without an error (0) leaves the check unknown, not passed.
  const Pooled blind = pool_runs({{1.0, 0.0, 1.0}, {5.0, 0.1, 1.0}});
  CHECK(std::isnan(blind.chi2));
  CHECK(std::isnan(blind.p_value));
  CHECK_FALSE(blind.disagree());
  CHECK(blind.estimate.stderr_ == Approx(t(1) * 2.0));  // the scatter still counts
  CHECK_THROWS_AS(pool_runs({}), std::invalid_argument);
}

TEST_CASE("the pooled error covers the truth when runs scatter beyond their own errors", "[replicas]") {
  // Each set: k runs whose levels scatter by 0.07 about 1, each run's mean
  // then off its level by its own error 0.045 (the figures at phi 0.79,
  // rate 1e-5: 6.9 % between runs, 4 - 5 % within). The mean's true error is
  // sqrt(0.07^2 + 0.045^2) / sqrt(k), the runs' own errors give 0.045 /
  // sqrt(k): 54 % of it. The t-scaled external error covers the truth in
  // 0.6827 of sets; the max with the internal one a little more (a
  // simulation of 200 000 sets: 0.685 at k = 8, 0.706 at k = 3); the
  // internal one alone in 0.41 (|z| < 0.54).
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss;
  const int sets = 4000;
  for (const auto& [k, expected] : {std::pair{8, 0.685}, std::pair{3, 0.706}}) {
    int covered = 0, covered_internal = 0, flagged = 0;
    for (int s = 0; s < sets; ++s) {
      std::vector<Estimate> runs;
      for (int r = 0; r < k; ++r) runs.push_back({1.0 + 0.07 * gauss(rng) + 0.045 * gauss(rng), 0.045, 50.0});
      const Pooled q = pool_runs(runs);
      covered += std::fabs(q.estimate.mean - 1.0) < q.estimate.stderr_;
      covered_internal += std::fabs(q.estimate.mean - 1.0) < q.internal;
      flagged += q.disagree();
    }
    INFO("k = " << k);
    // Binomial scatter of a fraction near 0.69 over 4000 sets: 0.0073; 4 of them.
    CHECK(covered / double(sets) == Approx(expected).margin(0.03));
    CHECK(covered_internal / double(sets) == Approx(0.41).margin(0.03));
    if (k == 8) {
      // chi2 = 3.42 chi2_7 here (the variance of a run about the mean over
      // the variance its error bar claims), so p < 0.01 (chi2 > 18.48) when
      // chi2_7 > 5.40: in 61 % of sets.
      CHECK(flagged / double(sets) == Approx(0.61).margin(0.05));
    }
  }
}

TEST_CASE("chi2 flags disagreement at its stated rate when runs agree", "[replicas]") {
  // Runs that scatter exactly as their error bars say: p is uniform, so p <
  // 0.01 in 1 % of sets (4000 sets: 40 +- 6.3).
  std::mt19937_64 rng(6);
  std::normal_distribution<double> gauss;
  int flagged = 0;
  for (int s = 0; s < 4000; ++s) {
    std::vector<Estimate> runs;
    for (int k = 0; k < 5; ++k) {
      const double e = 0.02 * (1 + k);  // unequal errors: the chi2 is about the weighted mean
      runs.push_back({1.0 + e * gauss(rng), e, 50.0});
    }
    flagged += pool_runs(runs).p_value < kDisagreeP;
  }
  CHECK(flagged >= 20);
  CHECK(flagged <= 62);
}

TEST_CASE("runs that differ only in seed pool, other dt stays apart, one trajectory counts once", "[replicas]") {
  std::vector<Point> pts = {run(22, 1.4e-4, 0.07e-4, "b"), run(21, 1.2e-4, 0.05e-4, "a"),
                            run(21, 1.3e-4, 0.06e-4, "a-short"), run(23, 1.3e-4, 0.06e-4, "c", 0.4),
                            run(21, 1.25e-4, 0.06e-4, "d", 0.4)};
  pts[2].observables["sigma"].n_eff = 10.0;  // the same seed's shorter run: left out
  pts[0].status = "budget_exhausted";
  pts[0].functions["P_q"] = {{1.0, 2.0}, {0.2, 0.8}, {0.01, 0.01}};
  pts[1].functions["P_q"] = {{1.0, 2.0}, {0.4, 0.6}, {0.01, 0.01}};
  std::size_t left_out = 99;
  const std::vector<Point> pooled = pool_replicas(pts, &left_out);
  CHECK(left_out == 1);  // "a-short": seed 21 at dt 0.05 again
  REQUIRE(pooled.size() == 2);
  REQUIRE(has_replicas(pooled));
  const Point& dt05 = pooled[0].dt == 0.05 ? pooled[0] : pooled[1];
  const Point& dt4 = pooled[0].dt == 0.05 ? pooled[1] : pooled[0];
  REQUIRE(dt05.runs.size() == 2);
  CHECK(dt05.runs[0].seed == 21);
  CHECK(dt05.runs[0].job_id == "a");
  CHECK(dt05.job_id == "a+b");
  CHECK(dt05.observables.at("sigma").mean == Approx(1.3e-4));
  CHECK(dt05.status == "budget_exhausted");  // one run did not converge
  CHECK(dt05.functions.at("P_q").value[0] == Approx(0.3));
  CHECK(dt05.functions.at("P_q").value[1] == Approx(0.7));
  // The scatter: t(1) x sd 0.1414 / sqrt(2).
  CHECK(dt05.functions.at("P_q").err[0] ==
        Approx(student_t_quantile(0.5 * (1.0 + stopping::kErrorConfidence), 1) * 0.1));
  REQUIRE(dt4.runs.size() == 2);
  CHECK(dt4.observables.at("sigma").mean == Approx(1.275e-4));
  // A point of one run comes back unchanged.
  const std::vector<Point> single = pool_replicas({pts[1]});
  REQUIRE(single.size() == 1);
  CHECK(single[0].runs.empty());
  CHECK(single[0].job_id == "a");
  CHECK_FALSE(has_replicas(single));
  // The table: one row per pooled point of several runs, every column.
  const std::string csv = replicas_csv(pooled);
  CHECK_THAT(csv, Catch::StartsWith("phi,rate,n,mu,k_n,k_t,gamma_n,zeta,dt,dt_bias_bound,runs,seeds,sigma,"
                                    "sigma_err,sigma_internal,sigma_external,sigma_chi2,sigma_dof,sigma_p\n"));
  CHECK_THAT(csv, Catch::Contains("\n0.79,1e-05,2500,1,1,0.5,0.1,0.1,0.05," + shortest(dt_bias_bound(dt05)) +
                                  ",2,21 22,"));
  CHECK_THAT(csv, Catch::Contains("\n0.79,1e-05,2500,1,1,0.5,0.1,0.1,0.4," + shortest(dt_bias_bound(dt4)) +
                                  ",2,21 23,"));
}

TEST_CASE("same-seed ties go to the smaller id, an observable of some runs pools over those", "[replicas]") {
  Point a = run(21, 1.0, 0.1, "b-id"), b = run(21, 2.0, 0.1, "a-id"), c = run(22, 3.0, 0.1, "c-id");
  c.observables["z"] = {4.0, 0.2, 30.0};
  Point from_file = run(23, 9.0, 0.1, "f-id");
  from_file.from_file = "start.xyz";  // another initial state: not pooled with random preparations
  std::size_t left_out = 0;
  const std::vector<Point> pooled = pool_replicas({a, b, c, from_file}, &left_out);
  CHECK(left_out == 1);
  REQUIRE(pooled.size() == 2);
  const Point& p = pooled[0].runs.empty() ? pooled[1] : pooled[0];
  REQUIRE(p.runs.size() == 2);
  CHECK(p.runs[0].job_id == "a-id");  // equal n_eff: the smaller id is kept
  CHECK(p.observables.at("sigma").mean == Approx(2.5));
  CHECK(p.observables.at("z").mean == 4.0);  // one run has z: that run's estimate
  CHECK(p.observables.at("z").stderr_ == 0.2);
}

TEST_CASE("the dt bias bound beside a pooled error is the dt rule's own", "[replicas]") {
  // dt "auto" at a 10 % target allows a bias of a quarter of it, 2.5 %: the
  // bound at that dt says so. Pooled over many runs the error falls below
  // 2.5 %, which is why the report shows the bound next to it.
  JobSpec job;
  job.phi = 0.79;
  job.rate = 1e-5;
  job.run.rel_error = 0.1;
  Point p = run(31, 1.3e-4, 0.013e-4, "x", dt_rule::auto_dt(job));
  CHECK(dt_bias_bound(p) == Approx(dt_rule::kBiasFraction * 0.1));
  // At the 2 % target the rule's dt is smaller and the bound is 0.5 %; it
  // grows as dt^2: dt 0.4 at rate 1e-5, a bound of 7.82 (0.4 / t_c)^2.
  job.run.rel_error = 0.02;
  p.dt = dt_rule::auto_dt(job);
  CHECK(dt_bias_bound(p) == Approx(0.005));
  p.dt = 0.4;
  CHECK(dt_bias_bound(p) == Approx(7.82 * std::pow(0.4 / dt_rule::contact_time(ModelParams{}), 2)));
}

TEST_CASE("a pooled point's status: converged when all are, planned_length when all ended by the rule",
          "[replicas][stopping]") {
  auto status_of = [](const std::vector<std::string>& statuses) {
    std::vector<Point> pts;
    for (std::size_t k = 0; k < statuses.size(); ++k) {
      pts.push_back(run(31 + k, 1.3e-4, 0.1e-4, "r" + std::to_string(k)));
      pts.back().status = statuses[k];
    }
    const std::vector<Point> pooled = pool_replicas(pts);
    REQUIRE(pooled.size() == 1);
    return pooled[0].status;
  };
  CHECK(status_of({"converged", "converged"}) == "converged");
  CHECK(status_of({"converged", "planned_length"}) == "planned_length");
  CHECK(status_of({"planned_length", "planned_length", "converged"}) == "planned_length");
  CHECK(status_of({"planned_length", "budget_exhausted"}) == "budget_exhausted");
  CHECK(status_of({"converged", "budget_exhausted"}) == "budget_exhausted");
  // Drawn filled (ended by the rule) unless a budget cut a run short.
  Point p = run(1, 1.0, 0.1, "x");
  for (const char* s : {"converged", "planned_length"}) {
    p.status = s;
    CHECK(p.ended_by_rule());
  }
  p.status = "budget_exhausted";
  CHECK_FALSE(p.ended_by_rule());
}
