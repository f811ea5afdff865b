// Independent runs of one point pooled (scheduler/report_replicas.h): the
// arithmetic on worked numbers, the grouping (which runs pool, which do
// not, one trajectory counted once), and the coverage of the pooled error
// bar over many simulated sets of runs whose levels scatter beyond their own
// error bars, as the runs at phi 0.79, rate 1e-5 do (docs/accuracy.md).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "scheduler/report_replicas.h"

using namespace rheo;
using namespace rheo::report;

namespace {

Point run(std::uint64_t seed, double sigma, double err, const std::string& id, double dt = 0.05) {
  Point p;
  p.job_id = id;
  p.phi = 0.79;
  p.rate = 1e-5;
  p.n = 2500;
  p.seed = seed;
  p.dt = dt;
  p.observables["sigma"] = {sigma, err, 50.0};
  return p;
}

}  // namespace

TEST_CASE("pooling two and three runs: mean, both errors, chi2 and its p-value", "[replicas]") {
  // Two runs 1.0 +- 0.1 and 1.4 +- 0.1: mean 1.2; internal sqrt(0.02) / 2 =
  // 0.0707; external sd 0.2828 / sqrt(2) = 0.2; chi2 = 2 (0.2 / 0.1)^2 = 8 on
  // one dof, p = erfc(sqrt(4)) = 0.00468.
  const Pooled two = pool_runs({{1.0, 0.1, 10.0}, {1.4, 0.1, 30.0}});
  CHECK(two.estimate.mean == Approx(1.2));
  CHECK(two.internal == Approx(std::sqrt(0.02) / 2.0));
  CHECK(two.external == Approx(0.2));
  CHECK(two.estimate.stderr_ == Approx(0.2));
  CHECK(two.estimate.n_eff == 40.0);
  CHECK(two.chi2 == Approx(8.0));
  CHECK(two.dof == 1);
  CHECK(two.p_value == Approx(std::erfc(2.0)).epsilon(1e-10));
  CHECK(two.p_value < kDisagreeP);
  // Three runs that agree: the error is the internal one, chi2 about the
  // weighted mean (1 / e^2 weights 4, 1, 1: m_w = 1.0), p = exp(-chi2 / 2).
  const Pooled three = pool_runs({{1.0, 0.05, 1.0}, {1.05, 0.1, 1.0}, {0.95, 0.1, 1.0}});
  CHECK(three.estimate.mean == Approx(1.0));
  CHECK(three.internal == Approx(std::sqrt(0.0025 + 0.01 + 0.01) / 3.0));
  CHECK(three.estimate.stderr_ == Approx(three.internal));
  CHECK(three.chi2 == Approx(0.25 + 0.25));
  CHECK(three.p_value == Approx(std::exp(-0.25)));
  // One run is itself.
  const Pooled one = pool_runs({{2.0, 0.3, 7.0}});
  CHECK(one.estimate.mean == 2.0);
  CHECK(one.estimate.stderr_ == 0.3);
  CHECK(one.dof == 0);
  CHECK(one.p_value == 1.0);
  CHECK_THROWS_AS(pool_runs({}), std::invalid_argument);
}

TEST_CASE("the pooled error covers the truth when runs scatter beyond their own errors", "[replicas]") {
  // Each set: 8 runs whose levels scatter by 0.07 about 1, each run's mean
  // then off its level by its own error 0.045 (the figures at phi 0.79,
  // rate 1e-5: 6.9 % between runs, 4 - 5 % within). The mean's true error is
  // sqrt(0.07^2 + 0.045^2 / 1) / sqrt(8) = 0.0294; the runs' own errors give
  // 0.0159. With the external error, |mean - 1| < error in 65 % of sets (a
  // t on 7 dof within one sd: 0.647; max(internal, external) a little more);
  // with the internal one alone, in 41 %.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss;
  const int sets = 4000;
  int covered = 0, covered_internal = 0, flagged = 0;
  for (int s = 0; s < sets; ++s) {
    std::vector<Estimate> runs;
    for (int k = 0; k < 8; ++k) runs.push_back({1.0 + 0.07 * gauss(rng) + 0.045 * gauss(rng), 0.045, 50.0});
    const Pooled q = pool_runs(runs);
    covered += std::fabs(q.estimate.mean - 1.0) < q.estimate.stderr_;
    covered_internal += std::fabs(q.estimate.mean - 1.0) < q.internal;
    flagged += q.p_value < kDisagreeP;
  }
  // Binomial scatter of a fraction near 0.65 over 4000 sets: 0.0075.
  CHECK(covered / double(sets) == Approx(0.66).margin(0.035));
  CHECK(covered_internal / double(sets) < 0.47);
  // chi2 = 3.42 chi2_7 here (the variance of a run about the mean over the
  // variance its error bar claims), so p < 0.01 (chi2 > 18.48) when chi2_7 >
  // 5.40: in 61 % of sets.
  CHECK(flagged / double(sets) == Approx(0.61).margin(0.05));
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
  const std::vector<Point> pooled = pool_replicas(pts);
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
  CHECK(dt05.functions.at("P_q").err[0] == Approx(0.1));  // the scatter: sd 0.1414 / sqrt(2)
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
  CHECK_THAT(csv, Catch::StartsWith("phi,rate,n,mu,dt,runs,seeds,sigma,sigma_err,sigma_internal,sigma_external,"
                                    "sigma_chi2,sigma_dof,sigma_p\n"));
  CHECK_THAT(csv, Catch::Contains("\n0.79,1e-05,2500,1,0.05,2,21 22,"));
  CHECK_THAT(csv, Catch::Contains("0.79,1e-05,2500,1,0.4,2,21 23,"));
}
