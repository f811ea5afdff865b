// The thread team's split of a sweep (worker/engine/thread_team.h): the
// timing-based Balance with synthetic timings (where it settles, what it
// ignores, when it starts over), and a real team whose worker thread is
// made slower than the caller, which must still run every item exactly
// once per sweep while the split moves items to the caller.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <numeric>
#include <thread>
#include <vector>

#include "worker/engine/thread_team.h"

using rheo::engine::Balance;
using rheo::engine::ThreadTeam;

namespace {

// The ticks from a sweep's start to each thread's end, when each item of
// thread t costs cost[t] and each thread starts `delay[t]` late.
std::vector<double> ends(const std::vector<int>& begin, const std::vector<double>& cost,
                         const std::vector<double>& delay) {
  std::vector<double> t(cost.size());
  for (std::size_t k = 0; k < cost.size(); ++k) t[k] = delay[k] + cost[k] * (begin[k + 1] - begin[k]);
  return t;
}

void check_cover(const std::vector<int>& begin, int count) {
  REQUIRE(begin.front() == 0);
  REQUIRE(begin.back() == count);
  for (std::size_t k = 1; k < begin.size(); ++k) REQUIRE(begin[k - 1] <= begin[k]);
}

}  // namespace

TEST_CASE("balance: even at first, then items in proportion to each thread's speed", "[team]") {
  Balance b;
  std::vector<int> begin;
  b.split(2, 100, begin);
  CHECK(begin == std::vector<int>{0, 50, 100});
  // Thread 1 takes twice as long per item: the fixed point of "share in
  // proportion to items per tick" is 2 : 1, i.e. a boundary at 66 or 67.
  for (int k = 0; k < 200; ++k) {
    b.record(ends(begin, {1.0, 2.0}, {0.0, 0.0}));
    b.split(2, 100, begin);
    check_cover(begin, 100);
  }
  CHECK(begin[1] >= 66);
  CHECK(begin[1] <= 67);
  CHECK(b.shares()[0] == Approx(2.0 / 3.0).margin(0.01));

  // Three threads, costs 1 : 1 : 3 -> shares 3 : 3 : 1 of 70 items.
  Balance c;
  for (int k = 0; k < 300; ++k) {
    c.split(3, 70, begin);
    check_cover(begin, 70);
    c.record(ends(begin, {1.0, 1.0, 3.0}, {0.0, 0.0, 0.0}));
  }
  c.split(3, 70, begin);
  CHECK(begin[1] == Approx(30).margin(1));
  CHECK(begin[2] - begin[1] == Approx(30).margin(1));
  CHECK(begin[3] - begin[2] == Approx(10).margin(1));
}

TEST_CASE("balance: a late start counts against the late thread, so the ends even out", "[team]") {
  Balance b;
  std::vector<int> begin;
  b.split(2, 100, begin);
  // Equal cost per item, but thread 1 starts 10 items' worth late: equal
  // ends need 55 : 45.
  for (int k = 0; k < 300; ++k) {
    b.record(ends(begin, {1.0, 1.0}, {0.0, 10.0}));
    b.split(2, 100, begin);
  }
  CHECK(begin[1] == Approx(55).margin(1));
}

TEST_CASE("balance: timing noise of a few per cent leaves the boundary where it is", "[team]") {
  Balance b;
  std::vector<int> begin;
  b.split(2, 40, begin);
  // Ticks that alternate 2 % either way: the even boundary (20) must hold.
  for (int k = 0; k < 200; ++k) {
    const double e = k % 2 ? 1.02 : 0.98;
    b.record(ends(begin, {1.0 * e, 1.0 / e}, {0.0, 0.0}));
    b.split(2, 40, begin);
    REQUIRE(begin[1] == 20);
  }
}

TEST_CASE("balance: a very slow thread keeps a least share, a missing measurement changes nothing, new sizes start even",
          "[team]") {
  Balance b;
  std::vector<int> begin;
  b.split(2, 100, begin);
  for (int k = 0; k < 500; ++k) {
    b.record(ends(begin, {1.0, 1000.0}, {0.0, 0.0}));
    b.split(2, 100, begin);
  }
  // The least share is a tenth of an even one: 5 of 100 items.
  CHECK(begin[1] == 95);
  CHECK(b.shares()[1] == Approx(0.05).margin(1e-9));

  const std::vector<double> before = b.shares();
  b.record({1.0, 0.0});  // a thread without a measurement
  CHECK(b.shares() == before);
  b.record({1.0});  // the wrong number of threads
  CHECK(b.shares() == before);

  b.split(2, 64, begin);  // another item count
  CHECK(begin == std::vector<int>{0, 32, 64});
  b.split(4, 64, begin);  // another team
  CHECK(begin == std::vector<int>{0, 16, 32, 48, 64});
}

TEST_CASE("balance: a very slow thread of four over few items keeps an item, so the split goes on moving", "[team]") {
  // 4 threads, 16 items: the least share (a tenth of a quarter) is 0.4 of
  // an item, which would round to nothing; thread 2 then could not be
  // measured and the split would stop for good. When thread 2 speeds up
  // again, its share must grow back.
  Balance b;
  std::vector<int> begin;
  b.split(4, 16, begin);
  for (int k = 0; k < 300; ++k) {
    b.record(ends(begin, {1.0, 1.0, 100.0, 1.0}, {0.0, 0.0, 0.0, 0.0}));
    b.split(4, 16, begin);
    check_cover(begin, 16);
    for (int t = 0; t < 4; ++t) REQUIRE(begin[t + 1] - begin[t] >= 1);
  }
  CHECK(begin[3] - begin[2] == 1);
  for (int k = 0; k < 300; ++k) {
    b.record(ends(begin, {1.0, 1.0, 1.0, 1.0}, {0.0, 0.0, 0.0, 0.0}));
    b.split(4, 16, begin);
  }
  CHECK(begin == std::vector<int>{0, 4, 8, 12, 16});
}

TEST_CASE("a team with a slow worker runs every item once per sweep and gives the caller more of them", "[team]") {
  ThreadTeam team(2);
  Balance balance;
  const std::thread::id caller = std::this_thread::get_id();
  constexpr int kItems = 64;
  std::vector<std::atomic<int>> hits(kItems);
  std::atomic<long> caller_items{0};
  constexpr int kSweeps = 300;
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    team.parallel_for(
        kItems,
        [&](int b, int e) {
          const bool on_caller = std::this_thread::get_id() == caller;
          // An item costs 2 us on the caller and 8 us on the worker.
          const auto spin = std::chrono::microseconds(on_caller ? 2 : 8);
          for (int i = b; i < e; ++i) {
            const auto until = std::chrono::steady_clock::now() + spin;
            while (std::chrono::steady_clock::now() < until) {
            }
            hits[i].fetch_add(1, std::memory_order_relaxed);
          }
          if (on_caller && sweep >= kSweeps - 100) caller_items += e - b;
        },
        &balance);
  }
  for (int i = 0; i < kItems; ++i) REQUIRE(hits[i].load() == kSweeps);
  // Even would be 32 items a sweep; the fixed point is 4 : 1, 51 of 64. The
  // check is looser than that, so that a loaded machine, which may take the
  // caller off its core for a while, does not fail it.
  CHECK(static_cast<double>(caller_items.load()) / 100.0 > 38.0);
}
