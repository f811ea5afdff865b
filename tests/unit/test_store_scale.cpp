// The store at the scale README.md "Promises" names: 100 000 jobs in one file. The
// counts must be right; how long submit, lease and status take is printed (a
// figure for docs/store.md), never asserted.
#include <catch2/catch.hpp>

#include <chrono>
#include <iostream>

#include "test_store_fixture.h"

using nlohmann::json;
using namespace rheo;
using rheo::test::result_for;
using rheo::test::TempDir;

TEST_CASE("status counts and running rows are exact with 100 000 jobs in the store (times printed, not asserted)", "[store][status][scale]") {
  TempDir dir;
  ManualClock clock(10000.0);
  Store s(dir.file("big.db"), &clock);
  std::vector<json> g;
  g.reserve(100000);
  for (int k = 0; k < 1000; ++k)
    for (int m = 0; m < 100; ++m) g.push_back({{"phi", 0.70 + 0.0001 * k}, {"rate", 1e-6 * (m + 1)}});
  using clk = std::chrono::steady_clock;
  const auto t0 = clk::now();
  CHECK(s.submit("big", g).added == 100000);
  const auto t1 = clk::now();
  for (int k = 0; k < 20; ++k) {
    const auto l = s.lease_next("w" + std::to_string(k), 30.0);
    if (k < 10) REQUIRE(s.complete(l->job_id, l->attempt, result_for(l->spec)));
    clock.advance(1.0);
  }
  const auto t2 = clk::now();
  const StatusReport all = s.status(std::nullopt);
  const auto t3 = clk::now();
  const StatusReport one = s.status(std::string("big"));
  const auto t4 = clk::now();
  CHECK(all.counts.at(JobState::queued) == 99980);
  CHECK(all.counts.at(JobState::running) == 10);
  CHECK(all.counts.at(JobState::done) == 10);
  CHECK(one.counts.at(JobState::queued) == 99980);
  CHECK(all.running.size() == 10);
  auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  std::cout << "store scale (100000 jobs): submit " << ms(t0, t1) << " ms, 20 leases + 10 results "
            << ms(t1, t2) << " ms, status (all) " << ms(t2, t3) << " ms, status (--sweep) " << ms(t3, t4)
            << " ms\n";
}
