// From sampled rows to reported observables (worker/run/scalar_series.h): the
// definitions of docs/result.md on series whose answers are known by hand.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/job_json.h"
#include "worker/run/series_estimates.h"

using namespace rheo;

namespace {

constexpr int kN = 100;
constexpr double kL = 10.0;

JobSpec job_with(std::vector<std::string> groups) {
  JobSpec j = job_from_json({{"phi", 0.8}, {"rate", 0.01}, {"n", kN}});
  j.observables = std::move(groups);
  return j;
}

// Row k of a series that alternates between two states A (even k) and B (odd k).
engine::InstantSample row(bool a) {
  engine::InstantSample s;
  s.pxx = a ? 1.0 : 3.0;
  s.pyy = a ? 1.0 : 3.0;  // p = 1 or 3
  s.pyx = a ? -0.5 : -0.5;  // sigma = 0.5 always
  s.pxy = -0.5;
  s.n_contacts = a ? 100 : 200;
  s.n_sliding = a ? 10 : 40;
  s.n_rattlers = a ? 10 : 20;
  s.z_nr = a ? 3.0 : 4.0;
  s.gamma_visc = 0.2;
  s.gamma_dashpot = 0.1;
  s.sum_u2 = a ? 1.0 * kN : 9.0 * kN;   // <|u|^2> = 1 or 9
  s.var_omega = a ? 4.0 : 4.0;
  return s;
}

ScalarSeries alternating(std::size_t n, double gamma_slide) {
  ScalarSeries s;
  for (std::size_t k = 0; k < n; ++k)
    append_sample(s, row(k % 2 == 0), static_cast<std::int64_t>(20 * (k + 1)), 0.01 * (k + 1), gamma_slide, kN);
  return s;
}

}  // namespace

TEST_CASE("flow observables: sigma = -P_yx, p = (P_xx + P_yy)/2, eta = sigma/gdot, mu_m a ratio of means",
          "[observables]") {
  Result r;
  estimate_observables(alternating(64, 0.0), 0, job_with({"flow"}), kL, r);
  const auto& o = r.observables;
  CHECK(o.at("sigma").mean == Approx(0.5));
  CHECK(o.at("sigma").stderr_ == 0.0);  // constant series
  CHECK(o.at("p").mean == Approx(2.0));
  CHECK(o.at("eta").mean == Approx(50.0));  // 0.5 / 0.01
  // mean(sigma) / mean(p) = 0.5 / 2 = 0.25, not mean(sigma / p) = (0.5 + 1/6) / 2 = 0.333.
  CHECK(o.at("mu_m").mean == Approx(0.25));
  CHECK(o.at("pyx").mean == Approx(-0.5));
  CHECK(o.count("z") == 0);
}

TEST_CASE("contact observables: z = 2 N_c / N, sliding fraction a ratio of counts, rattlers per particle",
          "[observables]") {
  Result r;
  estimate_observables(alternating(64, 0.0), 0, job_with({"contacts"}), kL, r);
  const auto& o = r.observables;
  CHECK(o.at("z").mean == Approx(3.0));           // 2 * 150 / 100
  CHECK(o.at("z_nr").mean == Approx(3.5));
  CHECK(o.at("sliding_fraction").mean == Approx(25.0 / 150.0));  // not (0.1 + 0.2) / 2
  CHECK(o.at("rattler_fraction").mean == Approx(0.15));
  CHECK(o.count("sigma") == 1);  // always reported
  CHECK(o.count("p") == 0);
}

TEST_CASE("dissipation observables: Gamma = sigma gdot L^2, and the closure of a balanced series is zero",
          "[observables]") {
  // Gamma = 0.5 * 0.01 * 100 = 0.5 = visc 0.2 + dashpot 0.1 + slide 0.2.
  Result r;
  estimate_observables(alternating(64, 0.2), 0, job_with({"dissipation"}), kL, r);
  const auto& o = r.observables;
  CHECK(o.at("gamma_total").mean == Approx(0.5));
  CHECK(o.at("gamma_fric").mean == Approx(0.3));
  CHECK(o.at("gamma_slide").mean == Approx(0.2));
  CHECK(o.at("closure").mean == Approx(0.0).margin(1e-15));

  Result unbalanced;  // 10 % of the input unaccounted for
  estimate_observables(alternating(64, 0.15), 0, job_with({"dissipation"}), kL, unbalanced);
  CHECK(unbalanced.observables.at("closure").mean == Approx(0.1));
}

TEST_CASE("velocity observables: roots of particle-and-sample averages", "[observables]") {
  Result r;
  estimate_observables(alternating(64, 0.0), 0, job_with({"velocities"}), kL, r);
  const auto& o = r.observables;
  CHECK(o.at("delta_v").mean == Approx(std::sqrt(5.0)));  // sqrt((1 + 9) / 2), not (1 + 3) / 2
  CHECK(o.at("delta_omega").mean == Approx(2.0));
  CHECK(o.at("dv_over_domega").mean == Approx(std::sqrt(5.0) / 2.0));
}

TEST_CASE("only the steady part counts, and too short a part gives no estimates", "[observables]") {
  ScalarSeries s = alternating(64, 0.0);
  // A transient of 16 rows with sigma = 10 before the steady rows.
  ScalarSeries t;
  engine::InstantSample hot = row(true);
  hot.pyx = -10.0;
  for (int k = 0; k < 16; ++k) append_sample(t, hot, 20 * (k + 1), 0.01 * (k + 1), 0.0, kN);
  for (std::size_t k = 0; k < s.size(); ++k) append_sample(t, row(k % 2 == 0), 20 * (k + 17), 0.01 * (k + 17), 0.0, kN);
  Result r;
  estimate_observables(t, 16, job_with({"flow"}), kL, r);
  CHECK(r.observables.at("sigma").mean == Approx(0.5));

  Result none;
  estimate_observables(t, t.size() - 7, job_with({"flow"}), kL, none);  // 7 < 2 * kMinBlocks
  CHECK(none.observables.empty());
}

TEST_CASE("the series survive a save/load round trip and truncate to a prefix", "[observables]") {
  ScalarSeries s = alternating(10, 0.3);
  BlobWriter w;
  s.save(w);
  const std::vector<std::uint8_t> blob = w.finish();
  BlobReader rd(blob);
  ScalarSeries back;
  back.load(rd);
  CHECK(rd.at_end());
  CHECK(back.size() == 10);
  CHECK(back.step == s.step);
  CHECK(back.u2 == s.u2);
  CHECK(back.gamma_slide == s.gamma_slide);
  back.truncate(4);
  CHECK(back.size() == 4);
  CHECK(back.pyx.size() == 4);
  CHECK(back.var_omega.size() == 4);
}
