// Threads at the tail of a sweep (scheduler/thread_grants.h): idle workers'
// cores go to the jobs still running on the same host, shared equally, and
// never across hosts.
#include <catch2/catch.hpp>

#include "scheduler/thread_grants.h"

using rheo::grant_threads;
using rheo::WorkerCores;

TEST_CASE("an idle worker's cores go to the job running beside it", "[unit]") {
  // `rheosweep run` on 2 cores: two one-thread workers, one left with the last job.
  const auto g = grant_threads({{"a", "h", 1, true, false, 2500}, {"b", "h", 1, false, true}}, 1024);
  REQUIRE(g.size() == 1);
  CHECK(g.at("a") == 2);
}

TEST_CASE("idle cores are shared equally, the remainder to the first running workers", "[unit]") {
  // 3 idle workers of 2 cores = 6 spare cores over 4 running one-core jobs: 2, 2, 1, 1 extra.
  const auto g = grant_threads({{"r3", "h", 1, true, false, 10000},
                                {"r1", "h", 1, true, false, 10000},
                                {"r2", "h", 1, true, false, 10000},
                                {"r4", "h", 1, true, false, 10000},
                                {"i1", "h", 2, false, true},
                                {"i2", "h", 2, false, true},
                                {"i3", "h", 2, false, true}},
                               1024);
  CHECK(g.at("r1") == 3);
  CHECK(g.at("r2") == 3);
  CHECK(g.at("r3") == 2);
  CHECK(g.at("r4") == 2);
  int total = 0;
  for (const auto& [id, t] : g) total += t;
  CHECK(total == 4 + 6);  // every core of the host in use, none counted twice
}

TEST_CASE("cores are never lent across hosts, and nothing is lent without an idle worker", "[unit]") {
  const auto g = grant_threads({{"a", "h1", 4, true, false, 10000},
                                {"b", "h2", 8, false, true},
                                {"c", "h2", 2, false, false},   // between jobs: lends nothing
                                {"d", "h3", 2, true, false, 10000}},
                               1024);
  CHECK(g.at("a") == 4);
  CHECK(g.at("d") == 2);
  CHECK(g.count("b") == 0);
  CHECK(g.count("c") == 0);
}

TEST_CASE("a grant stays within the engine's thread limit", "[unit]") {
  const auto g = grant_threads({{"a", "h", 1000, true, false, 10000000}, {"b", "h", 1000, false, true}}, 1024);
  CHECK(g.at("a") == 1024);
}

TEST_CASE("a small job is lent no more threads than its size uses", "[unit]") {
  // kParticlesPerLentThread = 1000: N = 300 stays on its own core, N = 2500
  // takes 2 of the 8 idle cores, N = 10000 would take up to 10.
  const std::vector<WorkerCores> idle8 = {{"i", "h", 8, false, true}};
  auto with = [&](int particles) {
    auto t = idle8;
    t.push_back({"a", "h", 1, true, false, particles});
    return grant_threads(t, 1024).at("a");
  };
  CHECK(with(300) == 1);
  CHECK(with(2500) == 2);
  CHECK(with(10000) == 9);
  CHECK(with(0) == 1);  // size unknown: nothing lent
}
