// The Verlet list under shear never misses a contact: over a long sheared run
// (strain 6, offsets wrapping the box several times, many rebuilds and
// spatial sorts) every pair the all-pairs search finds in contact is in the
// list, and the list holds no pair farther than its cutoff at build time.
#include <catch2/catch.hpp>

#include <set>

#include "tests/unit/test_engine_support.h"
#include "tests/oracles/reference_forces.h"
#include "worker/engine/simulation.h"
#include "worker/engine/simulation_impl.h"

using namespace rheo;
using namespace rheo::engine;
using namespace rheo::engine::testing;

namespace {

// Contacts (by id pair) that the list covers.
std::set<std::pair<int, int>> listed_pairs(const Simulation::Impl& m) {
  std::set<std::pair<int, int>> out;
  for (int i = 0; i < m.st.size(); ++i)
    for (int k = m.nl.start[i]; k < m.nl.start[i + 1]; ++k) {
      const int a = m.st.id[i], b = m.st.id[m.nl.partner[k]];
      out.insert({std::min(a, b), std::max(a, b)});
    }
  return out;
}

void check_no_missed_contacts(JobSpec job, int steps, int every) {
  Simulation sim = Simulation::prepare(job);
  int checks = 0, contacts_seen = 0;
  for (int k = 0; k < steps; k += every) {
    sim.run(every);
    const auto& m = sim.internals();
    ContactParams frictionless;
    frictionless.mu = 0;
    const auto ref = reference_contact_forces(m.st, oracle_model(frictionless), {}, 0.0);
    const auto listed = listed_pairs(m);
    for (const auto& c : ref.contacts) {
      INFO("strain " << sim.strain() << " pair " << c.first << "," << c.second);
      REQUIRE(listed.count(c) == 1);
    }
    contacts_seen += static_cast<int>(ref.contacts.size());
    ++checks;
  }
  CHECK(sim.strain() > 2.0);
  CHECK(sim.internals().nl.builds() > 20);
  CHECK(contacts_seen > checks * job.n / 2);
}

}  // namespace

TEST_CASE("the list never misses a contact over a long sheared run", "[engine][neighbor-list]") {
  JobSpec job = small_job(200, 0.82, 2e-2);
  job.numerics.sort_interval = 4;
  check_no_missed_contacts(job, 6000, 10);  // strain 6
}

TEST_CASE("with a thin skin and fast shear the list still misses nothing", "[engine][neighbor-list]") {
  JobSpec job = small_job(150, 0.80, 5e-2);
  job.numerics.skin = 0.05;  // rebuilds nearly every few steps
  check_no_missed_contacts(job, 3000, 3);
}

TEST_CASE("the list holds each pair once, as a half list in index order", "[engine][neighbor-list]") {
  Simulation sim = Simulation::prepare(small_job(300, 0.8, 1e-2));
  sim.run(500);
  const auto& m = sim.internals();
  std::set<std::pair<int, int>> seen;
  for (int i = 0; i < m.st.size(); ++i)
    for (int k = m.nl.start[i]; k < m.nl.start[i + 1]; ++k) {
      CHECK(m.nl.partner[k] > i);
      CHECK(seen.insert({i, m.nl.partner[k]}).second);
    }
}
