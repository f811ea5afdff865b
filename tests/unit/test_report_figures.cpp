// What `rheosweep report` plots, from results built by hand (no store, no
// gnuplot): series per phi, derived quantities and their errors, and figures
// skipped with a reason when no result has their data.
#include <catch2/catch.hpp>

#include <cmath>

#include "scheduler/report.h"
#include "scheduler/report_format.h"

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
  p.n = 1000;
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
  CHECK(f.series[0].key == "phi=0.78;n=1000;mu=1");
  CHECK(f.series[1].key == "phi=0.79;n=1000;mu=1");
  CHECK(f.series[0].label == "φ = 0.780");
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
  // The paper's line delta_v = 1.7 xi_v gdot, across the whole axis.
  REQUIRE(f.curves.size() == 1);
  CHECK(f.curves[0].kind == rheo::report::Curve::Kind::power);
  CHECK(f.curves[0].a == 1.7);
  CHECK(f.curves[0].b == 1.0);
  CHECK(f.curves[0].x_from == f.curves[0].x_to);
}

TEST_CASE("a figure whose data no result has is skipped, and says which data", "[report]") {
  std::vector<Point> pts = {point(0.8, 1e-3, {{"sigma", {1e-3, 1e-4, 5}}})};
  auto figs = build_figures(pts);
  CHECK_FALSE(figure(figs, "flow_curve").series.empty());
  for (const char* name : {"gamma_fric", "z_sigma", "loops_sigma", "dv_xi", "dissipation_xi", "p_q", "dv_domega",
                           "c_absomega", "c_omega"}) {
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
  // In rate order whatever the order of the points.
  CHECK(a.series[0].key == "rate=1e-05");
  CHECK(a.series[1].key == "rate=1e-04");
  CHECK(a.series[0].label == "γ̇ = 10^{-5}");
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

TEST_CASE("series are keyed by phi, N and mu, with labels naming N and mu only when they vary", "[report]") {
  auto at = [](double phi, int n, double mu) {
    Point p = point(phi, 1e-3, {{"sigma", {1e-3, 1e-4, 5}}, {"z", {3.0, 0.1, 5}}});
    p.n = n;
    p.mu = mu;
    p.job_id += "-" + std::to_string(n) + "-" + std::to_string(mu);
    return p;
  };
  std::vector<Point> pts = {at(0.8, 2500, 1.0), at(0.8, 1000, 1.0), at(0.8, 2500, 0.0), at(0.78, 2500, 1.0)};
  const auto figs = build_figures(pts);
  const auto f = figure(figs, "flow_curve");
  REQUIRE(f.series.size() == 4);
  // Sorted by (phi, N, mu); every phi with three decimals.
  CHECK(f.series[0].label == "φ = 0.780, N = 2500, μ = 1");
  CHECK(f.series[1].label == "φ = 0.800, N = 1000, μ = 1");
  CHECK(f.series[2].label == "φ = 0.800, N = 2500, μ = 0");
  CHECK(f.series[3].label == "φ = 0.800, N = 2500, μ = 1");
  CHECK(f.series[1].key == "phi=0.8;n=1000;mu=1");
  // The same group has the same colour in every figure.
  const auto z = figure(figs, "z_sigma");
  REQUIRE(z.series.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) CHECK(z.series[i].colour == f.series[i].colour);
  CHECK(f.series[0].colour != f.series[1].colour);

  // One N and one mu: the label is phi alone, with the decimals all phi need.
  const auto g = figure(build_figures({point(0.7925, 1e-3, {{"sigma", {1e-3, 0, 5}}}),
                                       point(0.8, 1e-3, {{"sigma", {2e-3, 0, 5}}})}),
                        "flow_curve");
  REQUIRE(g.series.size() == 2);
  CHECK(g.series[0].label == "φ = 0.7925");
  CHECK(g.series[1].label == "φ = 0.8000");
}

TEST_CASE("unconverged points are flagged, counted, and keep their place in the series", "[report]") {
  Point a = point(0.8, 1e-3, {{"sigma", {1e-3, 1e-4, 5}}});
  Point b = point(0.8, 1e-4, {{"sigma", {2e-4, 1e-5, 5}}});
  b.status = "budget_exhausted";
  const auto f = figure(build_figures({a, b}), "flow_curve");
  REQUIRE(f.series.size() == 1);
  REQUIRE(f.series[0].xy.size() == 2);
  CHECK_FALSE(f.series[0].xy[0].converged);  // sigma 2e-4 first
  CHECK(f.series[0].xy[0].job_id == b.job_id);
  CHECK(f.series[0].xy[1].converged);
  CHECK(f.points() == 2);
  CHECK(f.unconverged() == 1);
}

TEST_CASE("Gamma_visc and Gamma_fric over N gdot^2 against xi_v, with xi^2 and xi^3 guides through them",
          "[report]") {
  // Gamma_visc = 0.5 N gdot^2 xi^2 and Gamma_fric = 0.02 N gdot^2 xi^3 exactly:
  // the guides' prefactors are those numbers.
  std::vector<Point> pts;
  for (double xi : {2.0, 4.0, 8.0}) {
    const double rate = 1e-3 / xi, n = 1000;
    Point p = point(0.8, rate,
                    {{"xi_v", {xi, 0.1, 5}},
                     {"gamma_visc", {0.5 * n * rate * rate * xi * xi, 0.0, 5}},
                     {"gamma_fric", {0.02 * n * rate * rate * xi * xi * xi, 0.0, 5}}});
    p.n = 1000;
    pts.push_back(p);
  }
  const auto f = figure(build_figures(pts), "dissipation_xi");
  REQUIRE(f.series.size() == 2);
  CHECK(f.series[0].marker != f.series[1].marker);
  CHECK_THAT(f.series[0].label, Catch::Contains("visc"));
  CHECK(f.series[0].xy[2].y == Approx(0.5 * 64));
  CHECK(f.series[1].xy[2].y == Approx(0.02 * 512));
  REQUIRE(f.curves.size() == 2);
  CHECK(f.curves[0].b == 2.0);
  CHECK(f.curves[0].a == Approx(0.5));
  CHECK(f.curves[1].b == 3.0);
  CHECK(f.curves[1].a == Approx(0.02));
}

TEST_CASE("delta_v / delta_omega against rate with the paper's 0.32 d", "[report]") {
  std::vector<Point> pts = {point(0.8, 1e-3, {{"delta_v", {0.03, 0.001, 5}}, {"delta_omega", {0.1, 0.002, 5}}}),
                            point(0.8, 1e-4, {{"dv_over_domega", {0.31, 0.01, 5}}})};
  const auto f = figure(build_figures(pts), "dv_domega");
  REQUIRE(f.series.size() == 1);
  REQUIRE(f.series[0].xy.size() == 2);
  CHECK(f.series[0].xy[0].y == 0.31);                  // the result's own ratio
  CHECK(f.series[0].xy[1].y == Approx(0.3));           // else delta_v / delta_omega
  CHECK_FALSE(f.log_y);                                // the paper's linear axis
  REQUIRE(f.curves.size() == 1);
  CHECK(f.curves[0].kind == rheo::report::Curve::Kind::constant);
  CHECK(f.curves[0].a == 0.32);
}

TEST_CASE("C_|omega|(x) at the rate most phi share, with the fitted exponential's amplitude", "[report]") {
  // C = 0.8 exp(-x / 2) on the bins; the fit window [1, 4] as the result names it.
  Function1D c;
  for (double x = 0.25; x < 10; x += 0.5) {
    c.x.push_back(x);
    c.value.push_back(0.8 * std::exp(-x / 2));
    c.err.push_back(0.01);
  }
  auto with_c = [&](double phi, double rate) {
    Point p = point(phi, rate, {{"xi_omega", {2.0, 0.1, 5}}});
    p.functions["C_absomega"] = c;
    p.functions["C_omega"] = c;
    p.notes["xi_omega_fit"] = "exp(-x/xi) on ln C over x in [1.25, 3.75], 6 bins";
    return p;
  };
  std::vector<Point> pts = {with_c(0.78, 1e-4), with_c(0.8, 1e-4), with_c(0.8, 1e-3)};
  const auto figs = build_figures(pts);
  const auto f = figure(figs, "c_absomega");
  REQUIRE(f.series.size() == 2);  // rate 1e-4: two phi
  CHECK_THAT(f.title, Catch::Contains("10^{-4}"));
  CHECK(f.series[0].xy.size() == c.x.size());
  std::vector<rheo::report::Curve> fits;
  for (const auto& k : f.curves)
    if (k.kind == rheo::report::Curve::Kind::exponential) fits.push_back(k);
  REQUIRE(fits.size() == 2);
  CHECK(fits[0].a == Approx(0.8).epsilon(1e-9));
  CHECK(fits[0].b == 2.0);
  CHECK(fits[0].x_from == 1.25);
  CHECK(fits[0].colour == f.series[0].colour);
  CHECK(figure(figs, "c_omega").series.size() == 2);
}

TEST_CASE("the correlation figures: the lowest rate that four groups share, as the paper's at 1e-6", "[report]") {
  Function1D c;
  c.x = {0.5, 1.5};
  c.value = {0.5, 0.2};
  c.err = {0.01, 0.01};
  auto with_c = [&](double phi, double rate) {
    Point p = point(phi, rate, {});
    p.functions["C_absomega"] = c;
    return p;
  };
  std::vector<Point> pts;
  for (double phi : {0.77, 0.78, 0.79, 0.7935, 0.80}) pts.push_back(with_c(phi, 1e-5));
  for (double phi : {0.77, 0.78, 0.7935}) pts.push_back(with_c(phi, 1e-6));
  pts.push_back(with_c(0.7935, 2e-7));
  // Three groups at 1e-6: fewer than four, so the lowest rate with four or more.
  CHECK_THAT(figure(build_figures(pts), "c_absomega").title, Catch::Contains("10^{-5}"));
  pts.push_back(with_c(0.80, 1e-6));
  const auto f = figure(build_figures(pts), "c_absomega");
  CHECK_THAT(f.title, Catch::Contains("10^{-6}"));
  CHECK(f.series.size() == 4);
}

TEST_CASE("caption: every distinct parameter value, job counts by state, the units", "[report]") {
  rheo::report::Dataset d;
  Point a = point(0.8, 1e-3, {});
  a.n = 1000;
  Point b = a;
  b.n = 2500;
  b.mu = 0.0;
  d.points = {a, b};
  d.counts = {{"converged", 3}, {"budget_exhausted", 1}, {"queued", 2}};
  const auto lines = rheo::report::caption_lines(d);
  REQUIRE(lines.size() == 3);
  CHECK(lines[0] == "N = 1000, 2500;  μ = 0, 1;  k_t = 0.5;  ζ = 0.1;  γ_n = 0.1;  dt = 0.05 t_0");
  CHECK(lines[1] == "jobs: 6 (3 converged, 1 budget exhausted, 2 queued)");
  CHECK_THAT(lines[2], Catch::Contains("t_0"));
}

TEST_CASE("number formats: common decimals and powers of ten", "[report]") {
  using rheo::report::common_decimals;
  using rheo::report::power_of_ten;
  CHECK(common_decimals({0.78, 0.8}) == 3);
  CHECK(common_decimals({0.7935, 0.8}) == 4);
  CHECK(power_of_ten(1e-6) == "10^{-6}");
  CHECK(power_of_ten(2e-7) == "2×10^{-7}");
  CHECK(power_of_ten(3.16227766e-4) == "3.16×10^{-4}");
  CHECK(rheo::report::sci(2e-7) == "2e-07");
}
