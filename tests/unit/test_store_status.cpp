// `rheosweep status` reads aggregates: counts by state, the running jobs with
// their progress, and a throughput measured from completion times (so the ETA
// is the remaining count over a measured rate, not a guess).
#include <catch2/catch.hpp>

#include "test_store_fixture.h"

using nlohmann::json;
using namespace rheo;
using rheo::test::result_for;
using rheo::test::small_job;
using rheo::test::TempDir;

TEST_CASE("status counts states, lists running jobs and measures throughput", "[store][status]") {
  TempDir dir;
  ManualClock clock(10000.0);
  Store s(dir.file("s.db"), &clock);
  std::vector<json> g;
  for (int k = 0; k < 10; ++k) g.push_back(small_job(0.70 + 0.01 * k, 1e-4));
  s.submit("a", g);

  StatusReport r0 = s.status(std::nullopt);
  CHECK(r0.counts.at(JobState::queued) == 10);
  CHECK(r0.jobs_per_hour == 0.0);
  CHECK_FALSE(r0.eta_s);  // no completion yet: no honest ETA

  // Three completions 60 s apart: 2 intervals in 120 s = 60 jobs per hour.
  for (int k = 0; k < 3; ++k) {
    const auto l = s.lease_next("w", 30.0);
    REQUIRE(s.complete(l->job_id, l->attempt, result_for(l->spec)));
    clock.advance(60.0);
  }
  const auto running = s.lease_next("w7", 30.0);
  JobProgress p;
  p.phase = "transient";
  p.strain = 0.25;
  p.strain_target = 2.0;
  REQUIRE(s.renew(running->job_id, running->attempt, p, 30.0));

  const StatusReport r = s.status(std::nullopt);
  CHECK(r.counts.at(JobState::done) == 3);
  CHECK(r.counts.at(JobState::running) == 1);
  CHECK(r.counts.at(JobState::queued) == 6);
  CHECK(r.counts.at(JobState::failed) == 0);
  REQUIRE(r.running.size() == 1);
  CHECK(r.running[0].worker == "w7");
  CHECK(r.running[0].progress.strain == 0.25);
  CHECK(r.running[0].progress.phase == "transient");
  CHECK(r.completed_in_window == 3);
  CHECK(r.jobs_per_hour == Approx(60.0));
  REQUIRE(r.eta_s);
  CHECK(*r.eta_s == Approx(7 * 60.0));  // 7 remaining at one a minute

  // With nothing running the queue does not move: no ETA, however fast the
  // last completions were.
  REQUIRE(s.release(running->job_id, running->attempt, "worker stopping"));
  const StatusReport idle = s.status(std::nullopt);
  CHECK(idle.jobs_per_hour == Approx(60.0));
  CHECK_FALSE(idle.eta_s);

  // Completions older than the window no longer count.
  clock.advance(7200.0);
  CHECK(s.status(std::nullopt).completed_in_window == 0);
  CHECK_THROWS_WITH(s.status(std::string("nope")), Catch::Contains("no sweep named"));
}
