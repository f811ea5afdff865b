// Thread-count determinism and the kernel paths (docs/model.md "Contact
// kernel and threads"): a job gives the same bits with 1, 2, 3 and 4
// threads, with every SIMD path the CPU has, and across checkpoint/restore
// with a different thread count. The comparison is the whole checkpoint
// blob (state, forces, list, histories, sliding flags, slide energy, audit)
// byte for byte, after rebuilds and spatial sorts.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <stdexcept>

#include "tests/unit/test_engine_support.h"
#include "worker/engine/simd_path.h"
#include "worker/engine/simulation.h"
#include "worker/engine/simulation_impl.h"
#include "worker/engine/thread_team.h"

using namespace rheo;
using namespace rheo::engine;
using namespace rheo::engine::testing;

namespace {

// n = 1000: 16 force chunks, so 3 threads split them unevenly; rate 2e-2 and
// a sort every third build: many rebuilds and sorts within 1500 steps.
JobSpec threaded_job() {
  JobSpec job = small_job(1000, 0.82, 2e-2);
  job.numerics.sort_interval = 3;
  return job;
}

std::vector<std::uint8_t> run_with(const JobSpec& job, int threads, SimdPath path, int steps) {
  Simulation sim = Simulation::prepare(job);
  sim.set_threads(threads);
  sim.set_simd_path(path);
  sim.run(steps);
  REQUIRE(sim.internals().nl.builds() > 10);
  return sim.save();
}

}  // namespace

TEST_CASE("the same job gives the same bits with 1, 2, 3 and 4 threads", "[engine][threads]") {
  const JobSpec job = threaded_job();
  const auto one = run_with(job, 1, best_simd_path(), 1500);
  for (int t : {2, 3, 4}) {
    INFO("threads " << t);
    CHECK(run_with(job, t, best_simd_path(), 1500) == one);
  }
}

TEST_CASE("every kernel path gives the same bits, also threaded", "[engine][threads][simd]") {
  const JobSpec job = threaded_job();
  const auto ref = run_with(job, 1, supported_simd_paths().front(), 1500);  // baseline (plain off x86-64)
  for (SimdPath p : supported_simd_paths())
    for (int t : {1, 3}) {
      INFO("path " << to_string(p) << ", threads " << t);
      CHECK(run_with(job, t, p, 1500) == ref);
    }
}

TEST_CASE("the frictionless and dashpot-free fast paths are thread-count independent", "[engine][threads]") {
  JobSpec frictionless = threaded_job();
  frictionless.model.mu = 0.0;
  JobSpec no_dashpot = threaded_job();
  no_dashpot.model.gamma_n = 0.0;
  for (const JobSpec& job : {frictionless, no_dashpot})
    for (SimdPath p : supported_simd_paths()) {
      INFO("path " << to_string(p) << " mu " << job.model.mu << " gamma_n " << job.model.gamma_n);
      const auto one = run_with(job, 1, p, 800);
      CHECK(run_with(job, 2, p, 800) == one);
      CHECK(run_with(job, 4, p, 800) == one);
    }
}

TEST_CASE("restore with another thread count continues with the same bits", "[engine][threads][checkpoint]") {
  const JobSpec job = threaded_job();
  Simulation straight = Simulation::prepare(job);
  straight.run(1200);

  Simulation first = Simulation::prepare(job);
  first.set_threads(2);
  first.run(500);
  Simulation second = Simulation::restore(job, first.save());
  CHECK(second.threads() == 1);  // an execution setting: not in the checkpoint
  second.set_threads(3);
  second.run(400);
  Simulation third = Simulation::restore(job, second.save());
  third.set_threads(4);
  third.run(300);
  CHECK(third.save() == straight.save());
}

TEST_CASE("thread counts and kernel paths outside the allowed set are refused", "[engine][threads][simd]") {
  Simulation sim = Simulation::prepare(small_job(100, 0.8, 1e-3));
  CHECK_THROWS_WITH(sim.set_threads(0), Catch::Contains("threads: 0 is outside 1 .. 1024"));
  CHECK_THROWS_AS(sim.set_threads(5000), std::invalid_argument);
  CHECK_THROWS_WITH(simd_path_from_name("sse9"), Catch::Contains("RHEO_SIMD: 'sse9' is not a kernel path"));
  CHECK(simd_path_from_name("auto") == best_simd_path());
  for (SimdPath p : supported_simd_paths()) CHECK(simd_path_from_name(to_string(p)) == p);
}

TEST_CASE("RHEO_SIMD forces the default path", "[engine][simd]") {
  const char* old = std::getenv("RHEO_SIMD");
  const std::string saved = old ? old : "";
  for (SimdPath p : supported_simd_paths()) {
    setenv("RHEO_SIMD", to_string(p), 1);
    CHECK(default_simd_path() == p);
    CHECK(Simulation::prepare(small_job(100, 0.8, 1e-3)).simd_path() == p);
  }
  setenv("RHEO_SIMD", "nonsense", 1);
  CHECK_THROWS_AS(default_simd_path(), std::invalid_argument);
  if (old)
    setenv("RHEO_SIMD", saved.c_str(), 1);
  else
    unsetenv("RHEO_SIMD");
}

TEST_CASE("the list built on a thread team is the serial build's, histories and index included",
          "[engine][threads][neighbor-list]") {
  // A sheared state with histories to carry over: n = 1000 is 16 blocks of
  // 64, so 3 threads split them unevenly.
  Simulation sim = Simulation::prepare(threaded_job());
  sim.run(400);
  const auto& m = sim.internals();
  REQUIRE(m.nl.pairs() > 0);
  for (bool sort : {false, true}) {
    State s_serial = m.st;
    NeighborList serial = m.nl;
    serial.build(s_serial, sort);
    int with_history = 0;
    for (double x : serial.xi) with_history += x != 0.0;
    CHECK(with_history > 100);
    for (int t : {1, 2, 3, 4}) {
      INFO("sort " << sort << ", threads " << t);
      ThreadTeam team(t);
      State s = m.st;
      NeighborList nl = m.nl;
      nl.build(s, sort, &team);
      CHECK(s.id == s_serial.id);
      CHECK(s.x == s_serial.x);
      CHECK(nl.start == serial.start);
      CHECK(nl.partner == serial.partner);
      CHECK(nl.xi == serial.xi);
      CHECK(nl.sliding == serial.sliding);
      CHECK(nl.owner == serial.owner);
      CHECK(nl.rev_start == serial.rev_start);
      CHECK(nl.rev_pair == serial.rev_pair);
    }
  }
}
