// Determinism and checkpoint/restore (OpenMM's TestReferenceCheckpoints idea):
// the same job twice gives the same bits, and a run saved after k steps,
// restored and continued for m steps ends with exactly the state of a run
// that never stopped, also across neighbour-list rebuilds and spatial sorts.
#include <catch2/catch.hpp>

#include <cstring>

#include "tests/unit/test_engine_support.h"
#include "worker/engine/simulation.h"
#include "worker/engine/simulation_impl.h"
#include "worker/engine/skin_rule.h"

using namespace rheo;
using namespace rheo::engine;
using namespace rheo::engine::testing;

namespace {

JobSpec sheared_job() {
  JobSpec job = small_job(200, 0.82, 2e-2);  // strain 1 per 1000 steps: frequent rebuilds
  job.numerics.sort_interval = 3;           // and a spatial sort every third rebuild
  return job;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void require_identical(const Simulation& a, const Simulation& b) {
  const auto& A = a.internals();
  const auto& B = b.internals();
  CHECK(same_bits(A.st.x, B.st.x));
  CHECK(same_bits(A.st.y, B.st.y));
  CHECK(same_bits(A.st.ux, B.st.ux));
  CHECK(same_bits(A.st.uy, B.st.uy));
  CHECK(same_bits(A.st.omega, B.st.omega));
  CHECK(same_bits(A.st.fx, B.st.fx));
  CHECK(same_bits(A.st.torque, B.st.torque));
  CHECK(same_bits(A.st.id, B.st.id));
  CHECK(same_bits(A.nl.partner, B.nl.partner));
  CHECK(same_bits(A.nl.xi, B.nl.xi));
  CHECK(std::memcmp(&A.slide_energy, &B.slide_energy, sizeof(double)) == 0);
  CHECK(a.strain() == b.strain());
  CHECK(a.steps() == b.steps());
  CHECK(a.save() == b.save());  // everything else too, byte for byte
}

}  // namespace

TEST_CASE("the same job run twice gives identical bits", "[engine][determinism]") {
  const JobSpec job = sheared_job();
  Simulation a = Simulation::prepare(job);
  Simulation b = Simulation::prepare(job);
  a.run(1500);
  b.run(1500);
  require_identical(a, b);
  CHECK(a.slide_energy() > 0.0);  // friction was at work
}

TEST_CASE("run(k) gives the bits of k single steps", "[engine][determinism]") {
  // run() shares a sweep between consecutive steps (integrator.h, verlet_steps);
  // 1537 steps cross energy-audit points (every 100 steps), list rebuilds and
  // sorts, and end off an audit point. The blobs hold the sliding flags too:
  // step() writes them every step, run(k) on the last step of each segment
  // only, so this also pins which step's flags a segment leaves.
  const JobSpec job = sheared_job();
  Simulation a = Simulation::prepare(job);
  Simulation b = Simulation::prepare(job);
  for (int k = 0; k < 1537; ++k) a.step();
  b.run(1000);
  b.run(37);
  b.run(500);
  require_identical(a, b);
  CHECK(a.internals().nl.builds() > 5);
}

TEST_CASE("restore and continue gives the bits of a run that never stopped", "[engine][checkpoint]") {
  const JobSpec job = sheared_job();
  Simulation a = Simulation::prepare(job);
  a.run(700);
  const auto blob = a.save();
  const auto builds_at_save = a.internals().nl.builds();
  a.run(2500);
  // The continuation crossed several rebuilds and at least one spatial sort.
  const auto builds = a.internals().nl.builds() - builds_at_save;
  CHECK(builds >= 6);

  Simulation b = Simulation::restore(job, blob);
  CHECK(b.steps() == 700);
  b.run(2500);
  require_identical(a, b);
  // Observables read the same state, so they agree too.
  CHECK(a.measure().pxy == b.measure().pxy);
}

TEST_CASE("a blob saved right after a spatial sort restores bit-identically", "[engine][checkpoint]") {
  const JobSpec job = sheared_job();
  Simulation a = Simulation::prepare(job);
  // Step until a rebuild that sorted has just happened.
  std::int64_t last = a.internals().nl.builds();
  bool after_sort = false;
  for (int k = 0; k < 5000 && !after_sort; ++k) {
    a.step();
    const auto now = a.internals().nl.builds();
    after_sort = now != last && (now - 1) % job.numerics.sort_interval == 0;
    last = now;
  }
  // Without a sorting rebuild within 5000 steps the test would prove nothing.
  REQUIRE(after_sort);
  const auto blob = a.save();
  Simulation b = Simulation::restore(job, blob);
  a.run(800);
  b.run(800);
  require_identical(a, b);
}

TEST_CASE("halving dt after a restore changes the trajectory but stays deterministic", "[engine][checkpoint]") {
  const JobSpec job = sheared_job();
  Simulation a = Simulation::prepare(job);
  a.run(200);
  const auto blob = a.save();
  Simulation b = Simulation::restore(job, blob);
  Simulation c = Simulation::restore(job, blob);
  b.set_dt(job.numerics.dt / 2);
  c.set_dt(job.numerics.dt / 2);
  b.run(400);
  c.run(400);
  CHECK(b.dt() == job.numerics.dt / 2);
  CHECK(b.save() == c.save());
  a.run(200);
  CHECK(a.strain() == Approx(b.strain()).epsilon(1e-12));
}

TEST_CASE("an auto skin travels with the list: a restore under another dt keeps it", "[engine][checkpoint]") {
  JobSpec job = small_job(200, 0.82, 1e-4);  // auto skin 0.10, inside the clamp
  REQUIRE_FALSE(job.numerics.skin.has_value());  // "auto", the default
  Simulation a = Simulation::prepare(job);
  CHECK(a.internals().nl.skin() == auto_skin(job.rate, job.numerics.dt, job.n));
  a.run(300);
  // Under dt / 2 the rule would pick a thinner skin (1/sqrt(2)), but the saved
  // list was built with the old one and is complete only for it.
  JobSpec halved = job;
  halved.numerics.dt /= 2;
  REQUIRE(auto_skin(halved.rate, halved.numerics.dt, halved.n) < a.internals().nl.skin());
  Simulation b = Simulation::restore(halved, a.save());
  CHECK(b.internals().nl.skin() == a.internals().nl.skin());
  // An explicit skin is part of the trajectory's identity: it must match.
  JobSpec fixed = job;
  fixed.numerics.skin = 0.2;
  CHECK_THROWS_WITH(Simulation::restore(fixed, a.save()), Catch::Contains("numerics.skin"));
}

TEST_CASE("corrupt or mismatched blobs are refused with the reason", "[engine][checkpoint]") {
  const JobSpec job = sheared_job();
  Simulation a = Simulation::prepare(job);
  a.run(10);
  auto blob = a.save();

  auto corrupt = blob;
  corrupt[corrupt.size() / 2] ^= 0x01;
  CHECK_THROWS_WITH(Simulation::restore(job, corrupt), Catch::Contains("checksum"));

  JobSpec other = job;
  other.rate = 1e-3;
  CHECK_THROWS_WITH(Simulation::restore(other, blob), Catch::Contains("rate"));
  other = job;
  other.n = 202;
  CHECK_THROWS_WITH(Simulation::restore(other, blob), Catch::Contains("n = "));

  std::vector<std::uint8_t> truncated(blob.begin(), blob.begin() + 5);
  CHECK_THROWS(Simulation::restore(job, truncated));
}

TEST_CASE("a run started from a configuration with larger disks restores bit-identically", "[engine][checkpoint]") {
  // Radii 5 % above the standard ones change the list's cell size and
  // rebuild criterion (2 R_max + skin); the checkpoint carries R_max.
  const JobSpec job = sheared_job();
  Configuration c = Simulation::prepare(job).configuration();
  for (double& R : c.radius) R *= 1.05;
  Simulation a = Simulation::from_configuration(job, c);
  CHECK(a.internals().nl.r_max() == Approx(0.7 * 1.05));
  a.run(300);
  const auto blob = a.save();
  Simulation b = Simulation::restore(job, blob);
  CHECK(b.internals().nl.r_max() == a.internals().nl.r_max());
  a.run(1500);
  b.run(1500);
  require_identical(a, b);
}
