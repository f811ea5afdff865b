// Contact loops by face tracing (worker/analysis/loops.h), specified by
// lattices whose loops are known exactly, by Euler's formula on the torus
// (V - E + F = 0: loops = contacts - particles for one spanning network), and
// by the brute-force cycle counter on random networks.
#include <catch2/catch.hpp>

#include "tests/unit/lattice_fixtures.h"
#include "worker/analysis/contact_network.h"
#include "worker/analysis/loops.h"
#include "tests/oracles/reference_loops.h"
#include "worker/bench/disordered_packing.h"
#include "worker/geometry/lees_edwards.h"

using namespace rheo;
using namespace rheo::analysis;
using rheo::oracles::reference_loop_counts;

TEST_CASE("triangular lattice: every loop a triangle, n_l = 2") {
  const auto c = test::triangular_lattice();
  const auto net = contact_network(c);
  REQUIRE(net.bonds.size() == 3u * 56u);  // 6 contacts per site
  const auto s = count_loops(net);
  CHECK(s.particles == 56);
  CHECK(s.loops == 112);  // 2 triangles per site
  CHECK(s.by_size[3] == 112);
  CHECK(s.n_loops() == Approx(2.0));
  CHECK(s.n_k(3) == Approx(2.0));
  CHECK(s.n3_over_nl() == Approx(1.0));
  CHECK(s.euler_defect() == 0);
  CHECK(s.wrapping_faces == 0);
}

TEST_CASE("square lattice: every loop a square, n_l = 1") {
  const auto c = test::square_lattice(10);
  const auto s = count_loops(contact_network(c));
  CHECK(s.contacts == 200);
  CHECK(s.loops == 100);
  CHECK(s.by_size[4] == 100);
  CHECK(s.n_k(4) == Approx(1.0));
  CHECK(s.n_k(3) == 0.0);
  CHECK(s.n3_over_nl() == 0.0);
  CHECK(s.euler_defect() == 0);
}

TEST_CASE("honeycomb lattice: every loop a hexagon, n_l = 1/2") {
  const auto c = test::honeycomb_lattice();
  const auto net = contact_network(c);
  REQUIRE(net.bonds.size() == 168u);  // 3 contacts per site, 112 sites
  const auto s = count_loops(net);
  CHECK(s.loops == 56);
  CHECK(s.by_size[6] == 56);
  CHECK(s.n_loops() == Approx(0.5));
  CHECK(s.n_k(6) == Approx(0.5));
  CHECK(s.euler_defect() == 0);
}

TEST_CASE("explicit contacts give the same loops as contacts from overlaps") {
  auto c = test::triangular_lattice();
  for (const auto& b : contact_network(c).bonds) c.contacts.push_back({b.i, b.j, 1.0, 0.0, false});
  c.radius.assign(c.size(), 0.1);  // overlaps no longer matter: the list is used
  const auto s = count_loops(contact_network(c));
  CHECK(s.by_size[3] == 112);
  CHECK(s.euler_defect() == 0);
}

TEST_CASE("rattlers and dangling chains are pruned and leave the lattice loops") {
  const int m = 8;
  auto c = test::square_lattice(m);
  for (const auto& b : contact_network(c).bonds) c.contacts.push_back({b.i, b.j, 1.0, 0.0, false});
  auto add = [&](double x, double y) {
    c.x.push_back(x), c.y.push_back(y), c.radius.push_back(0.3);
    return c.size() - 1;
  };
  const int rattler = add(1.0, 1.0);
  // A chain of three hanging from site 0, with a side branch: peeled one by one.
  const int a = add(1.0, 2.0), b = add(1.2, 2.0), d = add(1.4, 2.0), branch = add(1.0, 2.2);
  c.contacts.push_back({0, a});
  c.contacts.push_back({a, b});
  c.contacts.push_back({b, d});
  c.contacts.push_back({a, branch});
  // A particle with a single contact.
  const int single = add(3.0, 3.0);
  c.contacts.push_back({test::square_index(m, 3, 3), single});
  const auto net = contact_network(c);
  const auto alive = prune_low_degree(net);
  for (int k : {rattler, a, b, d, branch, single}) CHECK(alive[k] == 0);
  for (int k = 0; k < m * m; ++k) CHECK(alive[k] == 1);
  const auto s = count_loops(net);
  CHECK(s.particles == m * m);
  CHECK(s.contacts == 2 * m * m);
  CHECK(s.by_size[4] == m * m);
  CHECK(s.n_k(4) == Approx(1.0));  // per particle of the pruned network
  CHECK(s.euler_defect() == 0);
}

TEST_CASE("a lattice sheared across the Lees-Edwards boundary keeps its loops") {
  // 16 x 16 square lattice sheared affinely by 0.3: vertical bonds have
  // length sqrt(1 + 0.3^2) = 1.044 < 2R = 1.08 < the diagonal 1.22. With the
  // box offset frac(strain) * L = 0.3 L the rows meet across the boundary as
  // inside the box; without it the top row would face the bottom row shifted
  // by half a spacing (distance 1.118 > 2R) and lose its 16 vertical bonds.
  const int m = 16;
  for (double strain : {0.3, 2.3, 7.3, -0.7}) {
    INFO("strain " << strain);
    const auto c = test::square_lattice(m, 0.54, strain, 0.3);
    const auto net = contact_network(c);
    CHECK(net.bonds.size() == 2u * m * m);
    const auto s = count_loops(net);
    CHECK(s.by_size[4] == m * m);
    CHECK(s.euler_defect() == 0);
    CHECK(s.wrapping_faces == 0);
  }
  // Negative control: the same positions in a box without the offset.
  const auto wrong = test::square_lattice(m, 0.54, 0.0, 0.3);
  const auto net = contact_network(wrong);
  CHECK(net.bonds.size() == 2u * m * m - m);
  const auto s = count_loops(net);
  CHECK(s.loops == m * m - m);   // one row of squares is missing ...
  CHECK(s.wrapping_faces == 2);  // ... and leaves a band that wraps the torus
  // The band is one annular face (Euler characteristic 0, traced as two
  // walks), so V - E + F still balances: the defect stays 0, and it is the
  // wrapping count that shows the network does not span.
  CHECK(s.euler_defect() == 0);
}

TEST_CASE("a chain around the torus bounds no loop, an island has one loop and a defect") {
  // Chain: 10 particles in one row of a box of 10, each touching two.
  Configuration chain;
  chain.L = 10;
  for (int i = 0; i < 10; ++i) {
    chain.x.push_back(i + 0.5), chain.y.push_back(5.0), chain.radius.push_back(0.52);
  }
  const auto s = count_loops(contact_network(chain));
  CHECK(s.particles == 10);
  CHECK(s.loops == 0);
  CHECK(s.wrapping_faces == 2);  // above and below the chain
  CHECK(s.euler_defect() == 0);  // 0 loops = 10 contacts - 10 particles
  // Island: one triangle in a big box. Its inside is a loop; its outside, a
  // face with negative area, is not. Euler: 1 loop vs 3 - 3 = 0.
  Configuration tri;
  tri.L = 20;
  tri.x = {5.0, 6.0, 5.5};
  tri.y = {5.0, 5.0, 5.0 + std::sqrt(0.75)};
  tri.radius = {0.52, 0.52, 0.52};
  const auto t = count_loops(contact_network(tri));
  CHECK(t.loops == 1);
  CHECK(t.by_size[3] == 1);
  CHECK(t.negative_faces == 1);
  CHECK(t.euler_defect() == 1);
}

TEST_CASE("face tracing matches the brute-force cycle counter on random packings") {
  // Random networks have loops of every size; the reference enumerates simple
  // cycles of up to 10 particles and keeps the empty ones. Also on the
  // sticking sub-network (a random third of contacts marked sliding), which
  // breaks up into islands with dangling ends.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    for (double phi : {0.80, 0.86}) {
      INFO("seed " << seed << " phi " << phi);
      auto c = bench::disordered_packing(160, phi, seed, 1.37);
      auto net = contact_network(c);
      std::mt19937_64 rng(seed);
      for (auto& b : net.bonds) b.sliding = rng() % 3 == 0;
      for (const auto& network : {net, sticking_subnetwork(net)}) {
        const auto fast = count_loops(network);
        const auto ref = reference_loop_counts(c, network, 10);
        for (int k = 3; k <= 8; ++k) CHECK(fast.by_size[k] == ref[k]);
        int ref_9_10 = ref[9] + ref[10];
        CHECK(fast.by_size[9] >= ref_9_10);
        CHECK(fast.loops > 0);
      }
    }
  }
}

TEST_CASE("a compressed random packing is one spanning network: Euler holds") {
  const auto c = bench::disordered_packing(400, 0.86, 7);
  const auto s = count_loops(contact_network(c));
  CHECK(s.particles > 350);
  CHECK(s.euler_defect() == 0);
  CHECK(s.wrapping_faces == 0);
  // The paper's n_l = z/2 - 1, with z of the pruned network (Euler).
  CHECK(s.n_loops() == Approx(double(s.contacts) / s.particles - 1.0));
}

TEST_CASE("loops do not depend on where the packing sits in a sheared box, nor on labels") {
  // Translating every particle (and re-wrapping with the Lees-Edwards offset)
  // or relabelling them is a symmetry: the loop census must not change.
  const auto c = bench::disordered_packing(300, 0.84, 11, 2.61);
  const auto s0 = count_loops(contact_network(c));
  auto moved = c;
  const auto box = LeesEdwardsBox::of(c);
  for (int i = 0; i < moved.size(); ++i) {
    moved.x[i] += 3.3, moved.y[i] += 0.61 * c.L;
    box.wrap(moved.x[i], moved.y[i]);
  }
  auto relabelled = c;
  for (int i = 0; i < c.size(); ++i) {
    const int k = c.size() - 1 - i;
    relabelled.x[k] = c.x[i], relabelled.y[k] = c.y[i], relabelled.radius[k] = c.radius[i];
  }
  for (const auto& other : {moved, relabelled}) {
    const auto s = count_loops(contact_network(other));
    CHECK(s.by_size == s0.by_size);
    CHECK(s.contacts == s0.contacts);
    CHECK(s.particles == s0.particles);
  }
  CHECK(s0.loops > 100);
}
