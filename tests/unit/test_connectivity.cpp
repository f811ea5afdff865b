// Coarse-grained connectivity q_i and P(q) (worker/analysis/connectivity.h).
#include <catch2/catch.hpp>

#include "tests/oracles/reference_correlations.h"
#include "worker/analysis/connectivity.h"
#include "worker/bench/disordered_packing.h"
#include "worker/geometry/lees_edwards.h"

using namespace rheo;
using namespace rheo::analysis;
using rheo::oracles::coarse_grained_contacts_reference;

namespace {

// Six particles in a box of 20, contacts given explicitly:
//   0 (5, 5), 1 (6, 5), 2 (5.5, 5.9): a triangle;  3 (7.5, 5) touches 1;
//   4 (15, 15) alone;  5 (5, 8.5) no contact, 2.65 from 2, 3.5 from 0.
// z = 2, 3, 2, 1, 0, 0. Neighbourhoods (|r| < 3, self included):
//   q0 = (z0+z1+z2+z3)/4 = 2,  q1 = (z0+z1+z2+z3)/4 = 2,
//   q2 = (z0+z1+z2+z3+z5)/5 = 1.6,  q3 = (z0+z1+z2+z3)/4 = 2,
//   q4 = 0,  q5 = (z2+z5)/2 = 1.
Configuration hand_case() {
  Configuration c;
  c.L = 20;
  c.x = {5, 6, 5.5, 7.5, 15, 5};
  c.y = {5, 5, 5.9, 5, 15, 8.5};
  c.radius.assign(6, 0.5);
  c.contacts = {{0, 1}, {1, 2}, {0, 2}, {1, 3}};
  return c;
}

const std::vector<double> q_expected = {2, 2, 1.6, 2, 0, 1};

}  // namespace

TEST_CASE("q by hand on six particles") {
  const auto c = hand_case();
  const auto z = contact_numbers(contact_network(c));
  CHECK(z == std::vector<int>{2, 3, 2, 1, 0, 0});
  const auto q = coarse_grained_contacts_reference(c, z, 3.0);
  for (int i = 0; i < 6; ++i) CHECK(q[i] == Approx(q_expected[i]));
  const auto qf = coarse_grained_contacts(c, z, 3.0);
  for (int i = 0; i < 6; ++i) CHECK(qf[i] == Approx(q_expected[i]));
}

TEST_CASE("P(q) by hand: a density over bins of 0.2") {
  const auto c = hand_case();
  const auto p = connectivity_histogram(c, contact_network(c));
  // q = 0, 1, 1.6 once each and q = 2 three times among 6: P = count / (6 * 0.2).
  auto bin = [&](double q) { return static_cast<int>(q / 0.2 + 1e-9); };
  CHECK(p.value[bin(2.0)] == Approx(3 / 1.2));
  CHECK(p.value[bin(1.6)] == Approx(1 / 1.2));
  CHECK(p.value[bin(1.0)] == Approx(1 / 1.2));
  CHECK(p.value[bin(0.0)] == Approx(1 / 1.2));
  double norm = 0;
  for (double v : p.value) norm += v * p.bin_width;
  CHECK(norm == Approx(1.0));
  CHECK(p.x[bin(2.0)] == Approx(2.1));  // bin [2.0, 2.2)
}

TEST_CASE("q does not change when the cluster straddles a sheared boundary") {
  for (double strain : {0.0, 0.45, 3.8}) {
    INFO("strain " << strain);
    auto c = hand_case();
    c.strain = strain;
    const auto box = LeesEdwardsBox::of(c);
    for (int i = 0; i < c.size(); ++i) {
      c.x[i] += 13.0, c.y[i] += 13.0;  // cluster now crosses the top-right corner
      box.wrap(c.x[i], c.y[i]);
    }
    const auto z = contact_numbers(contact_network(c));
    const auto q = coarse_grained_contacts(c, z, 3.0);
    for (int i = 0; i < 6; ++i) CHECK(q[i] == Approx(q_expected[i]));
  }
}

TEST_CASE("cell-grid q equals the all-pairs reference on a random packing") {
  const auto c = bench::disordered_packing(600, 0.84, 9, 0.71);
  const auto z = contact_numbers(contact_network(c));
  const auto fast = coarse_grained_contacts(c, z, 3.0), ref = coarse_grained_contacts_reference(c, z, 3.0);
  for (int i = 0; i < c.size(); ++i) CHECK(fast[i] == ref[i]);  // sums of integers: exact
}
