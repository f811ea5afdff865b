// What `rheosweep report` plots, from results built by hand (no store, no
// gnuplot): series per phi, derived quantities and their errors, and figures
// skipped with a reason when no result has their data.
#include <catch2/catch.hpp>

#include <cmath>

#include "scheduler/report.h"

using rheo::Estimate;
using rheo::Function1D;
using rheo::report::build_figures;
using rheo::report::FigureData;
using rheo::report::Point;

namespace {

Point point(double phi, double rate, std::map<std::string, Estimate> obs) {
  Point p;
  p.job_id = "job-" + std::to_string(phi) + "-" + std::to_string(rate);
  p.phi = phi;
  p.rate = rate;
  p.observables = std::move(obs);
  return p;
}

FigureData figure(const std::vector<FigureData>& figs, const std::string& name) {
  for (const auto& f : figs)
    if (f.name == name) return f;
  FAIL("no figure " << name);
  throw 0;
}

}  // namespace

TEST_CASE("flow curve: one series per phi, eta = sigma / rate when the result has no eta", "[report]") {
  std::vector<Point> pts = {
      point(0.79, 1e-3, {{"sigma", {2e-3, 1e-4, 10}}}),
      point(0.78, 1e-4, {{"sigma", {5e-5, 5e-6, 10}}}),
      point(0.78, 1e-3, {{"sigma", {3e-4, 3e-5, 10}}, {"eta", {0.31, 0.02, 10}}}),
  };
  const auto f = figure(build_figures(pts), "flow_curve");
  REQUIRE(f.series.size() == 2);
  CHECK(f.series_keys == std::vector<std::string>{"0.78", "0.79"});
  CHECK(f.log_x);
  CHECK(f.log_y);
  // phi = 0.78, sorted by sigma: the rate-1e-4 point first.
  REQUIRE(f.series[0].xy.size() == 2);
  const auto& a = f.series[0].xy[0];
  CHECK(a.x == 5e-5);
  CHECK(a.x_err == 5e-6);
  CHECK(a.y == Approx(5e-5 / 1e-4).epsilon(1e-15));      // derived: 0.5
  CHECK(a.y_err == Approx(5e-6 / 1e-4).epsilon(1e-15));  // sigma's error / rate
  // The result's own eta wins over the derived one.
  CHECK(f.series[0].xy[1].y == 0.31);
  CHECK(f.series[0].xy[1].y_err == 0.02);
}

TEST_CASE("Gamma_fric / Gamma: ratio with first-order independent-error propagation", "[report]") {
  // r = 0.3 / 0.6 = 0.5; relative errors 0.1 and 0.1 -> 0.5 * sqrt(0.02).
  std::vector<Point> pts = {point(0.8, 1e-4, {{"gamma_fric", {0.3, 0.03, 5}}, {"gamma_total", {0.6, 0.06, 5}}})};
  const auto f = figure(build_figures(pts), "gamma_fric");
  REQUIRE(f.series.size() == 1);
  REQUIRE(f.series[0].xy.size() == 1);
  CHECK(f.series[0].xy[0].x == 1e-4);
  CHECK(f.series[0].xy[0].y == Approx(0.5));
  CHECK(f.series[0].xy[0].y_err == Approx(0.5 * std::sqrt(0.02)));
}

TEST_CASE("n3/n_l: the result's ratio, or n3 / n_loops when only those are there", "[report]") {
  std::vector<Point> pts = {
      point(0.8, 1e-4, {{"sigma", {1e-4, 1e-5, 5}}, {"n3_over_nl", {0.2, 0.01, 5}}}),
      point(0.8, 1e-3, {{"sigma", {1e-3, 1e-4, 5}}, {"n3", {0.12, 0.0, 5}}, {"n_loops", {0.4, 0.0, 5}}}),
  };
  const auto f = figure(build_figures(pts), "loops_sigma");
  REQUIRE(f.series.size() == 1);
  REQUIRE(f.series[0].xy.size() == 2);
  CHECK(f.series[0].xy[0].y == 0.2);
  CHECK(f.series[0].xy[1].y == Approx(0.3));
}

TEST_CASE("delta_v / rate against xi_v carries the paper's slope 1.7 as reference", "[report]") {
  std::vector<Point> pts = {point(0.79, 1e-5, {{"delta_v", {3.4e-5, 1e-6, 5}}, {"xi_v", {2.0, 0.1, 5}}})};
  const auto f = figure(build_figures(pts), "dv_xi");
  REQUIRE(f.series.size() == 1);
  CHECK(f.series[0].xy[0].x == 2.0);
  CHECK(f.series[0].xy[0].y == Approx(3.4));
  CHECK(f.ref_slope == 1.7);
}

TEST_CASE("a figure whose data no result has is skipped, and says which data", "[report]") {
  std::vector<Point> pts = {point(0.8, 1e-3, {{"sigma", {1e-3, 1e-4, 5}}})};
  auto figs = build_figures(pts);
  CHECK_FALSE(figure(figs, "flow_curve").series.empty());
  for (const char* name : {"gamma_fric", "z_sigma", "loops_sigma", "dv_xi", "p_q"}) {
    const auto f = figure(figs, name);
    INFO(name);
    CHECK(f.series.empty());
    CHECK_THAT(f.skip_reason, Catch::Contains("no finished result has"));
  }
  CHECK_THAT(figure(figs, "z_sigma").skip_reason, Catch::Contains("z"));
  CHECK_THAT(figure(figs, "p_q").skip_reason, Catch::Contains("P_q"));
}

TEST_CASE("non-positive values on a log axis are left out and counted", "[report]") {
  std::vector<Point> pts = {
      point(0.8, 1e-3, {{"sigma", {-1e-6, 1e-6, 5}}}),  // noise around zero stress
      point(0.8, 1e-2, {{"sigma", {1e-2, 1e-3, 5}}}),
  };
  const auto f = figure(build_figures(pts), "flow_curve");
  REQUIRE(f.series.size() == 1);
  CHECK(f.series[0].xy.size() == 1);
  CHECK(f.dropped == 1);
}

TEST_CASE("P(q): one figure per phi, one series per rate, with the function's errors", "[report]") {
  Function1D pq{{2.0, 2.5, 3.0}, {0.2, 0.5, 0.3}, {0.01, 0.02, 0.01}};
  std::vector<Point> pts = {point(0.7935, 1e-5, {}), point(0.7935, 1e-4, {}), point(0.8, 1e-4, {})};
  for (auto& p : pts) p.functions["P_q"] = pq;
  auto figs = build_figures(pts);
  const auto a = figure(figs, "p_q_phi0.7935");
  REQUIRE(a.series.size() == 2);
  CHECK(a.series_keys == std::vector<std::string>{"1e-05", "0.0001"});
  REQUIRE(a.series[0].xy.size() == 3);
  CHECK(a.series[0].xy[1].x == 2.5);
  CHECK(a.series[0].xy[1].y == 0.5);
  CHECK(a.series[0].xy[1].y_err == 0.02);
  CHECK(figure(figs, "p_q_phi0.8").series.size() == 1);
}

TEST_CASE("a skipped figure passes on the result's own note on why the quantity is missing", "[report]") {
  Point p = point(0.8, 1e-2, {{"delta_v", {1e-3, 1e-4, 5}}});
  p.notes["xi_v_fit"] = "no fit: fewer than 3 bins above the noise floor";
  const auto f = figure(build_figures({p}), "dv_xi");
  CHECK(f.series.empty());
  CHECK_THAT(f.skip_reason, Catch::Contains("both delta_v and xi_v"));
  CHECK_THAT(f.skip_reason, Catch::Contains("xi_v_fit: no fit: fewer than 3 bins"));
}
