// Several connections leasing from one file at once (as several broker
// threads or processes would): BEGIN IMMEDIATE makes lease_next atomic, so
// every job is handed out exactly once and completes exactly once.
#include <catch2/catch.hpp>

#include <atomic>
#include <set>
#include <thread>

#include "test_store_fixture.h"

using nlohmann::json;
using namespace rheo;
using rheo::test::result_for;
using rheo::test::small_job;
using rheo::test::TempDir;

TEST_CASE("four connections draining one queue lease every job exactly once", "[store][concurrency]") {
  TempDir dir;
  const std::string path = dir.file("s.db");
  constexpr int kJobs = 120;
  {
    Store s(path);
    std::vector<json> g;
    for (int k = 0; k < kJobs; ++k) g.push_back(small_job(0.5 + 0.001 * k, 1e-4));
    REQUIRE(s.submit("a", g).added == kJobs);
  }
  std::atomic<int> completed{0}, refused{0};
  std::vector<std::vector<std::string>> leased(4);
  std::vector<std::thread> threads;
  for (int w = 0; w < 4; ++w)
    threads.emplace_back([&, w] {
      Store s(path);  // one connection per thread
      while (auto l = s.lease_next("w" + std::to_string(w), 60.0)) {
        leased[w].push_back(l->job_id);
        if (s.complete(l->job_id, l->attempt, result_for(l->spec)))
          ++completed;
        else
          ++refused;
      }
    });
  for (auto& t : threads) t.join();

  std::multiset<std::string> all;
  for (const auto& v : leased) all.insert(v.begin(), v.end());
  CHECK(all.size() == kJobs);
  CHECK(std::set<std::string>(all.begin(), all.end()).size() == kJobs);  // no job twice
  CHECK(completed == kJobs);
  CHECK(refused == 0);
  Store s(path);
  const StatusReport r = s.status(std::nullopt);
  CHECK(r.counts.at(JobState::done) == kJobs);
  for (const ResultRow& row : s.results({})) CHECK(row.attempt == 1);
}
