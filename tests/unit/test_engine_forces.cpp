// The fast contact forces (Verlet half list, per-pair kernel then gather,
// templated fast paths) equal the all-pairs reference written straight from
// docs/model.md, to rounding, on every kernel path the CPU has (baseline, AVX2,
// AVX-512; plain off x86-64): forces, torques, updated histories and the
// dissipated sliding energy, on random sheared configurations that straddle
// the Lees-Edwards boundary, at strains whose offset is beyond one box length.
// The paths also agree with each other bit for bit (same operations per pair).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "tests/unit/test_engine_support.h"
#include "worker/engine/forces.h"
#include "tests/oracles/reference_forces.h"
#include "worker/engine/simd_path.h"
#include "worker/geometry/lees_edwards.h"

using rheo::LeesEdwardsBox;
using namespace rheo::engine;
using namespace rheo::engine::testing;

namespace {

// Gives a random history to every listed pair, in contact or not (the latter
// test the "opened contact" bookkeeping), and returns them keyed by id.
HistoryMap seed_histories(const State& s, NeighborList& nl, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  HistoryMap h;
  for (int i = 0; i < s.size(); ++i)
    for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const double xi = 0.05 * (uniform01(rng) - 0.5);
      nl.xi[k] = xi;
      const int a = s.id[i], b = s.id[nl.partner[k]];
      h[{std::min(a, b), std::max(a, b)}] = xi;
    }
  return h;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// The fast forces of one path on a fresh copy of the configuration.
struct PathResult {
  State s;
  NeighborList nl;
  double slide = 0.0;
};

PathResult compare_path(double strain, const ContactParams& p, bool sort, SimdPath path);

void compare(double strain, const ContactParams& p, bool sort) {
  std::vector<PathResult> results;
  for (SimdPath path : supported_simd_paths()) {
    INFO("kernel path " << to_string(path));
    results.push_back(compare_path(strain, p, sort, path));
  }
  for (std::size_t q = 1; q < results.size(); ++q) {
    INFO("path " << to_string(supported_simd_paths()[q]) << " against " << to_string(supported_simd_paths()[0]));
    CHECK(same_bits(results[q].s.fx, results[0].s.fx));
    CHECK(same_bits(results[q].s.fy, results[0].s.fy));
    CHECK(same_bits(results[q].s.torque, results[0].s.torque));
    CHECK(same_bits(results[q].nl.xi, results[0].nl.xi));
    CHECK(same_bits(results[q].nl.sliding, results[0].nl.sliding));
    CHECK(std::memcmp(&results[q].slide, &results[0].slide, sizeof(double)) == 0);
  }
}

PathResult compare_path(double strain, const ContactParams& p, bool sort, SimdPath path) {
  const double dt = 0.05;
  State s = random_sheared_state(300, 0.84, 0.03, strain, 7 + static_cast<std::uint64_t>(strain * 100));
  NeighborList nl(0.2, kRadiusLarge);
  nl.build(s, sort);
  // Without friction there are no histories (the fast path never reads them).
  const HistoryMap before = p.friction() ? seed_histories(s, nl, 99) : HistoryMap{};
  const ReferenceForces ref = reference_contact_forces(s, oracle_model(p), before, dt);

  // The configuration really straddles the boundary: count contacts whose
  // minimum image crosses y = 0 (so the offset enters).
  int across = 0;
  for (int i = 0; i < s.size(); ++i)
    for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const int j = nl.partner[k];
      const double dy = s.y[i] - s.y[j];
      const double dx = s.x[i] - s.x[j];
      double mx = dx, my = dy;
      minimum_image(LeesEdwardsBox(s.L, s.offset()), mx, my);
      if (std::fabs(dy) > 0.5 * s.L && mx * mx + my * my < 1.96) ++across;
    }
  CHECK(across > 3);
  REQUIRE(ref.contacts.size() > 200u);

  std::fill(s.fx.begin(), s.fx.end(), 0.0);
  std::fill(s.fy.begin(), s.fy.end(), 0.0);
  std::fill(s.torque.begin(), s.torque.end(), 0.0);
  const double slide = add_contact_forces(s, nl, p, dt, path);

  // Scale of one contact force: k_n times the largest overlap (~1 here).
  const double tol = 1e-12 * p.kn * 1.4;
  for (int i = 0; i < s.size(); ++i) {
    INFO("particle " << i << " strain " << strain);
    CHECK(std::fabs(s.fx[i] - ref.fx[i]) < tol);
    CHECK(std::fabs(s.fy[i] - ref.fy[i]) < tol);
    CHECK(std::fabs(s.torque[i] - ref.torque[i]) < tol);
  }
  const auto fast_h = nl.histories(s);
  REQUIRE(fast_h.size() == ref.histories.size());
  for (const auto& h : fast_h) {
    const auto it = ref.histories.find({h.a, h.b});
    REQUIRE(it != ref.histories.end());
    CHECK(std::fabs(h.xi - it->second) < 1e-15);
  }
  CHECK(slide == Approx(ref.slide_energy).epsilon(1e-12));
  if (p.friction()) CHECK(ref.slide_energy > 0.0);
  return {s, nl, slide};
}

}  // namespace

TEST_CASE("minimum image across the sheared boundary shifts dx by the offset", "[engine][lees-edwards]") {
  // L = 10, strain 0.25 -> offset 2.5. Particle i near the top at (1, 9.8), j
  // near the bottom at (8, 0.1): j's image above sits at (8 + 2.5 - 10, 10.1),
  // so r_ij = (1 - 0.5, 9.8 - 10.1) = (0.5, -0.3).
  const LeesEdwardsBox box(10.0, 2.5);
  double dx = 1.0 - 8.0, dy = 9.8 - 0.1;
  minimum_image(box, dx, dy);
  CHECK(dx == Approx(0.5));
  CHECK(dy == Approx(-0.3));
  // Strain 3.25 gives the same offset as 0.25: the offset is frac(strain) L.
  double rx, ry;
  reference_separation(10.0, 3.25, 1.0, 9.8, 8.0, 0.1, rx, ry);
  CHECK(rx == Approx(0.5));
  CHECK(ry == Approx(-0.3));
}

TEST_CASE("a particle leaving through the top re-enters at the bottom shifted by -offset", "[engine][lees-edwards]") {
  const LeesEdwardsBox box(10.0, 2.5);
  double x = 1.0, y = 10.2;
  wrap_into_box(box, x, y);
  CHECK(y == Approx(0.2));
  CHECK(x == Approx(8.5));  // 1 - 2.5 + 10
  double x2 = 9.0, y2 = -0.1;
  wrap_into_box(box, x2, y2);
  CHECK(y2 == Approx(9.9));
  CHECK(x2 == Approx(1.5));  // 9 + 2.5 - 10
}

TEST_CASE("fast forces equal the all-pairs reference, friction and dashpot on", "[engine][forces]") {
  ContactParams p;  // paper's: kn 1, kt 0.5, gamma_n 0.1, mu 1
  for (double strain : {0.0, 0.37, 0.93, 1.61, 7.25}) compare(strain, p, false);
}

TEST_CASE("fast forces equal the reference after a spatial sort", "[engine][forces]") {
  ContactParams p;
  for (double strain : {0.52, 3.9}) compare(strain, p, true);
}

TEST_CASE("fast paths equal the reference: frictionless, no dashpot, small mu", "[engine][forces]") {
  ContactParams frictionless;
  frictionless.mu = 0.0;
  ContactParams no_dashpot;
  no_dashpot.gamma_n = 0.0;
  ContactParams no_spring;
  no_spring.kt = 0.0;
  ContactParams slippery;
  slippery.mu = 0.05;  // many contacts at the Coulomb cap
  for (const auto& p : {frictionless, no_dashpot, no_spring, slippery}) compare(1.3, p, false);
}
