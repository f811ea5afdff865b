// Warm start as a property of the sweep (sweeps.warm_start) and the broker's
// hold-back test (warm_start::held_back, scheduler/warm_start_dispatch.h) on
// a real SQLite store, leasing exactly as the broker does. A job of a
// warm-start sweep is not leased while a higher-rate job of its chain (same
// phi, N, seed, model) is queued or running; once that one is final (done,
// failed or cancelled) it is. The top of every chain never waits, so while
// anything is queued something is leased: no deadlock.
#include <catch2/catch.hpp>

#include <sstream>

#include "common/job_json.h"
#include "scheduler/warm_start_dispatch.h"
#include "test_store_fixture.h"
#include "warm_start_fixture.h"
#include "worker/io/xyz.h"
#include "worker/run/job_runner.h"

using nlohmann::json;
using namespace rheo;
using rheo::test::result_for;
using rheo::test::small_job;
using rheo::test::TempDir;

namespace {

// The broker's lease call (Broker::dispatch).
std::optional<Lease> lease(Store& s, const std::string& worker = "w") {
  return s.lease_next(worker, 60.0, [&s](const QueuedJob& q) { return warm_start::held_back(s, q); });
}

double rate_of(const std::optional<Lease>& l) { return l->spec.at("rate").get<double>(); }

void finish(Store& s, const Lease& l, Status status = Status::converged) {
  REQUIRE(s.complete(l.job_id, l.attempt, result_for(l.spec, 2e-4, status)));
}

// The sequence number of a job's first event of `kind` (0 if none).
std::int64_t first_seq(const Store& s, const std::string& job_id, const std::string& kind) {
  const auto e = s.job_events(job_id, kind);
  return e.empty() ? 0 : e.front().seq;
}

json with_seed(json spec, int seed) {
  spec["seed"] = seed;
  return spec;
}

}  // namespace

TEST_CASE("a warm-start sweep leases each chain from high to low rate, one rate at a time", "[warm_start]") {
  TempDir dir;
  Store s(dir.file("s.db"));
  s.submit("ws", {small_job(0.80, 1e-4), small_job(0.80, 1e-3), small_job(0.80, 1e-2)}, /*warm_start=*/true);

  const auto top = lease(s, "w1");
  REQUIRE(top);
  CHECK(rate_of(top) == 1e-2);
  CHECK(top->warm_start);
  // Two workers idle: 1e-3 waits for the running 1e-2, 1e-4 for both.
  CHECK_FALSE(lease(s, "w2"));
  finish(s, *top);

  const auto mid = lease(s, "w2");
  REQUIRE(mid);
  CHECK(rate_of(mid) == 1e-3);
  CHECK_FALSE(lease(s, "w1"));
  finish(s, *mid);

  const auto low = lease(s, "w1");
  REQUIRE(low);
  CHECK(rate_of(low) == 1e-4);
  // The log shows the order: each lease after its source's result.
  CHECK(first_seq(s, mid->job_id, "lease") > first_seq(s, top->job_id, "complete"));
  CHECK(first_seq(s, low->job_id, "lease") > first_seq(s, mid->job_id, "complete"));
}

TEST_CASE("the top of every chain never waits: chains at other phi go on in parallel", "[warm_start]") {
  TempDir dir;
  Store s(dir.file("s.db"));
  s.submit("ws", {small_job(0.78, 1e-3), small_job(0.78, 1e-2), small_job(0.80, 1e-3), small_job(0.80, 1e-2)}, true);
  const auto a = lease(s), b = lease(s);
  REQUIRE(a);
  REQUIRE(b);
  CHECK(rate_of(a) == 1e-2);
  CHECK(rate_of(b) == 1e-2);
  CHECK(a->spec.at("phi") != b->spec.at("phi"));
  CHECK_FALSE(lease(s));  // both lower rates wait
  finish(s, *b);
  const auto c = lease(s);
  REQUIRE(c);
  CHECK(c->spec.at("phi") == b->spec.at("phi"));
  CHECK(rate_of(c) == 1e-3);
}

TEST_CASE("a higher-rate job that failed or was cancelled holds nobody back, with no usable state the job starts cold",
          "[warm_start]") {
  TempDir dir;
  Store s(dir.file("s.db"));
  SECTION("failed: an unstable result") {
    s.submit("ws", {small_job(0.80, 1e-3), small_job(0.80, 1e-2)}, true);
    const auto top = lease(s);
    REQUIRE(top);
    CHECK_FALSE(lease(s));
    finish(s, *top, Status::unstable);
    REQUIRE(s.job(top->job_id)->state == JobState::failed);
    const auto low = lease(s);
    REQUIRE(low);
    CHECK(rate_of(low) == 1e-3);
    // pick_source skips a failed job: the spec goes out unchanged, cold.
    const auto start = warm_start::start_for(s, *low, low->spec);
    CHECK(start.spec == low->spec);
    CHECK_FALSE(start.configuration);
    CHECK(s.job_events(low->job_id, "warm-start").empty());
  }
  SECTION("cancelled: the higher rate belongs to another sweep") {
    // The warm sweep is older, so its job is first in the queue, yet it
    // waits for the other sweep's queued job of its chain at a higher rate.
    s.submit("lo", {small_job(0.80, 1e-3)}, true);
    s.submit("hi", {small_job(0.80, 1e-2)});
    SECTION("queued, it is leased first") {
      const auto first = lease(s);
      REQUIRE(first);
      CHECK(rate_of(first) == 1e-2);
      CHECK_FALSE(first->warm_start);
      CHECK_FALSE(lease(s));
    }
    SECTION("cancelled, it holds nobody") {
      REQUIRE(s.cancel("hi") == 1);
      const auto first = lease(s);
      REQUIRE(first);
      CHECK(rate_of(first) == 1e-3);
    }
  }
}

TEST_CASE("only jobs of warm-start sweeps wait, and only for their own chain", "[warm_start]") {
  TempDir dir;
  Store s(dir.file("s.db"));
  SECTION("a sweep without warm start runs its rates side by side") {
    s.submit("cold", {small_job(0.80, 1e-4), small_job(0.80, 1e-3), small_job(0.80, 1e-2)});
    for (double r : {1e-2, 1e-3, 1e-4}) {
      const auto l = lease(s);
      REQUIRE(l);
      CHECK(rate_of(l) == r);
      CHECK_FALSE(l->warm_start);
    }
  }
  SECTION("another seed is another chain") {
    s.submit("ws", {with_seed(small_job(0.80, 1e-3), 1), with_seed(small_job(0.80, 1e-2), 2)}, true);
    REQUIRE(lease(s));
    const auto other = lease(s);
    REQUIRE(other);
    CHECK(rate_of(other) == 1e-3);
  }
  SECTION("a job linked to a warm-start sweep is warm-started, whichever sweep submitted it first") {
    s.submit("cold", {small_job(0.80, 1e-3), small_job(0.80, 1e-2)});
    s.submit("ws", {small_job(0.80, 1e-3)}, true);
    const auto top = lease(s);
    REQUIRE(top);
    CHECK_FALSE(top->warm_start);
    CHECK_FALSE(lease(s));  // the linked 1e-3 waits
    finish(s, *top);
    const auto low = lease(s);
    REQUIRE(low);
    CHECK(low->warm_start);
  }
}

TEST_CASE("a job whose start is already fixed does not wait again", "[warm_start]") {
  TempDir dir;
  Store s(dir.file("s.db"));
  s.submit("ws", {small_job(0.80, 1e-3), small_job(0.80, 1e-2)}, true);
  const auto top = lease(s);
  REQUIRE(top);
  const std::string final_state = "64\n(the rest of an XYZ file)\n";
  REQUIRE(s.complete(top->job_id, top->attempt, result_for(top->spec, 2e-4, Status::converged), nullptr, &final_state));
  auto low = lease(s);
  REQUIRE(low);
  SECTION("it has a checkpoint of its own") {
    REQUIRE(s.store_checkpoint(low->job_id, low->attempt, 0.5, Blob{1, 2, 3}));
  }
  SECTION("its warm start is recorded") {
    REQUIRE(s.record_warm_start(low->job_id, low->attempt, top->job_id));
    CHECK(s.warm_start_of(low->job_id)->xyz == final_state);
  }
  REQUIRE(s.release(low->job_id, low->attempt, "worker stopping"));
  // Its source runs again (extended to a tighter error): the low job resumes
  // anyway, with the start it had.
  REQUIRE(s.extend(std::nullopt, {top->job_id}, 1e-3) == 1);
  const auto again_top = lease(s);
  REQUIRE(again_top);
  CHECK(again_top->job_id == top->job_id);
  const auto again_low = lease(s);
  REQUIRE(again_low);
  CHECK(again_low->job_id == low->job_id);
}

TEST_CASE("after waiting, a job starts from its source's final state (real runs)", "[warm_start]") {
  TempDir dir;
  Store s(dir.file("s.db"));
  auto job = [](double rate) { return job_to_json(rheo::test::chain_job(rate)); };
  s.submit("ws", {job(1e-3), job(1e-2)}, true);
  const auto top = lease(s);
  REQUIRE(top);
  CHECK_FALSE(lease(s));
  std::string final_state;
  RunHooks hooks;
  hooks.on_final_state = [&](const Configuration& c) {
    std::ostringstream out;
    io::write_xyz(out, c);
    final_state = out.str();
  };
  const Result r = run_job(job_from_json(top->spec), hooks);
  REQUIRE(r.status == Status::budget_exhausted);
  REQUIRE(s.complete(top->job_id, top->attempt, result_to_json(r).dump(), nullptr, &final_state));

  const auto low = lease(s);
  REQUIRE(low);
  REQUIRE(low->warm_start);
  const auto start = warm_start::start_for(s, *low, low->spec);
  const auto events = s.job_events(low->job_id, "warm-start");
  REQUIRE(events.size() == 1);
  CHECK(events[0].text == "from " + top->job_id);
  CHECK(start.source_id == top->job_id);
  REQUIRE(start.configuration);
  CHECK(*start.configuration == final_state);
  CHECK(start.spec.at("init").at("from_file") == "");  // nothing on a filesystem
}
