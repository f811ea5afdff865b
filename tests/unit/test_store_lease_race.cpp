// lease_next chooses in a read snapshot, outside the write lock, and leases
// with a compare-and-set (scheduler/store_lease.cpp): two stores on one real
// SQLite file that choose the same job lease it once; the one that loses the
// race reads again and leases another job.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <thread>

#include "scheduler/lease_order.h"
#include "scheduler/warm_start_dispatch.h"
#include "test_store_fixture.h"

using nlohmann::json;
using namespace rheo;
using rheo::test::result_for;
using rheo::test::small_job;
using rheo::test::TempDir;

TEST_CASE("a pick that another store beats to its job leases the next one", "[store][concurrency]") {
  TempDir dir;
  const std::string path = dir.file("s.db");
  Store a(path), b(path);
  a.submit("s", {small_job(0.80, 1e-2), small_job(0.80, 1e-3), small_job(0.80, 1e-4)});
  std::optional<Lease> taken_by_b;
  int picks = 0;
  // a's pick takes the first job, but the first time it is asked, b (another
  // connection) leases that very job while a is still choosing. Were the pick
  // run inside a's write transaction, b would wait on the lock and fail.
  const QueuePick pick = [&](const std::vector<QueuedJob>&) -> std::size_t {
    if (++picks == 1) taken_by_b = b.lease_next("b", 60.0);
    return 0;
  };
  const auto got = a.lease_next("a", 60.0, {}, pick);
  REQUIRE(taken_by_b);
  REQUIRE(got);
  CHECK(picks == 2);  // lost the race once, read again
  CHECK(taken_by_b->spec.at("rate").get<double>() == 1e-2);
  CHECK(got->spec.at("rate").get<double>() == 1e-3);
  CHECK(got->job_id != taken_by_b->job_id);
  CHECK(got->attempt == 1);
  const auto row = a.job(taken_by_b->job_id);
  REQUIRE(row);
  CHECK(row->worker == "b");
  CHECK(row->attempt == 1);
  CHECK(a.job_events(taken_by_b->job_id, "lease").size() == 1);  // one lease, one event
}

TEST_CASE("two processes leasing from one warm-start queue lease every job exactly once", "[store][concurrency]") {
  TempDir dir;
  const std::string path = dir.file("s.db");
  constexpr int kPhis = 12, kRates = 6;
  {
    Store s(path);
    std::vector<json> g;
    for (int i = 0; i < kPhis; ++i)
      for (int k = 0; k < kRates; ++k) g.push_back(small_job(0.70 + 0.01 * i, 1e-2 / std::pow(3.0, k)));
    REQUIRE(s.submit("ws", g, /*warm_start=*/true).added == kPhis * kRates);
  }
  // Each child leases as the broker does (hold-back and lpt pick), completes
  // what it leased (which frees the next rate of the chain) and writes the
  // job ids it leased, one a line, until nothing is queued.
  std::vector<pid_t> kids;
  for (int w = 0; w < 2; ++w) {
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      int rc = 0;
      try {
        Store s(path);
        std::ofstream out(dir.file("leased" + std::to_string(w)));
        const QueuePick pick = lpt_pick(s);
        while (s.queued_count() > 0) {
          const auto l = s.lease_next("w" + std::to_string(w), 60.0,
                                      [&s](const QueuedJob& q) { return warm_start::held_back(s, q); }, pick);
          if (!l) {  // every queued job waits for a job the other process runs
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
            continue;
          }
          out << l->job_id << " " << l->attempt << "\n" << std::flush;
          if (!s.complete(l->job_id, l->attempt, result_for(l->spec))) rc = 3;
        }
      } catch (...) {
        rc = 2;
      }
      _exit(rc);
    }
    kids.push_back(pid);
  }
  for (pid_t pid : kids) {
    int status = 0;
    REQUIRE(waitpid(pid, &status, 0) == pid);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
  }
  std::map<std::string, int> times;
  int by_each[2] = {0, 0};
  for (int w = 0; w < 2; ++w) {
    std::ifstream in(dir.file("leased" + std::to_string(w)));
    std::string id;
    int attempt = 0;
    while (in >> id >> attempt) {
      ++times[id];
      ++by_each[w];
      CHECK(attempt == 1);
    }
  }
  CHECK(times.size() == static_cast<std::size_t>(kPhis * kRates));
  for (const auto& [id, n] : times) CHECK(n == 1);
  CHECK(by_each[0] + by_each[1] == kPhis * kRates);
  Store s(path);
  CHECK(s.status(std::nullopt).counts.at(JobState::done) == kPhis * kRates);
  // The hold-back held each chain across both processes: a job was leased
  // only after every higher rate of its chain had completed.
  for (const ResultRow& row : s.results({})) {
    const auto leases = s.job_events(row.job_id, "lease");
    REQUIRE(leases.size() == 1);
    for (const ResultRow& above : s.results({})) {
      if (above.phi != row.phi || !(above.rate > row.rate)) continue;
      const auto done = s.job_events(above.job_id, "complete");
      REQUIRE(done.size() == 1);
      CHECK(done.front().seq < leases.front().seq);  // the chain's higher rates finished first
    }
  }
}
