// "No allocation in the step once warmed up" (docs/model.md "Neighbour list"): this test binary
// replaces the global operator new with a counting one and shears a packing
// for strain 1.5 (list rebuilds, spatial sorts every other rebuild, energy
// audits, Coulomb sliding) after a warm-up; the step must not allocate.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include "tests/unit/test_engine_support.h"
#include "worker/engine/simulation.h"
#include "worker/engine/simulation_impl.h"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace rheo;
using namespace rheo::engine;
using namespace rheo::engine::testing;

TEST_CASE("the step allocates nothing once warmed up", "[engine][allocation]") {
  JobSpec job = small_job(300, 0.82, 1e-2);
  job.numerics.sort_interval = 2;
  Simulation sim = Simulation::prepare(job);
  sim.run(1000);  // warm-up: the list and scratch arrays reach their sizes
  const auto builds = sim.internals().nl.builds();
  const long before = g_allocations.load();
  sim.run(3000);
  const long during = g_allocations.load() - before;
  CHECK(sim.internals().nl.builds() - builds >= 4);  // rebuilds and sorts happened
  CHECK(sim.slide_energy() > 0.0);
  CHECK(during == 0);
}
