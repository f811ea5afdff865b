// The store's promises (docs/store.md), on real SQLite files: one job per
// identity, the documented queue order, stale attempts refused with nothing
// changed, expired leases re-queued with their checkpoint, one completion per
// attempt, bad results refused, cancel / resume / extend.
#include <catch2/catch.hpp>

#include "scheduler/job_identity.h"
#include "scheduler/store_commands.h"
#include "test_store_fixture.h"

using nlohmann::json;
using namespace rheo;
using rheo::test::result_for;
using rheo::test::small_job;
using rheo::test::TempDir;

namespace {

std::vector<json> grid(const std::vector<double>& phis, const std::vector<double>& rates) {
  std::vector<json> out;
  for (double p : phis)
    for (double r : rates) out.push_back(small_job(p, r));
  return out;
}

std::string id_of(const json& spec) { return job_identity(spec).id; }

std::int64_t count_events(const Store& s, const std::string& kind) {
  std::int64_t n = 0;
  for (const Event& e : s.events())
    if (e.kind == kind) ++n;
  return n;
}

JobProgress progress(double strain) {
  JobProgress p;
  p.phase = "measuring";
  p.strain = strain;
  p.strain_target = 2.0;
  p.rel_error = 0.05;
  p.steps = 100;
  return p;
}

const Blob kBlob = {1, 2, 3, 4, 5};

}  // namespace

TEST_CASE("submitting a grid twice adds nothing the second time", "[store]") {
  TempDir dir;
  ManualClock clock;
  Store s(dir.file("s.db"), &clock);
  const auto g = grid({0.78, 0.79}, {1e-5, 1e-4, 1e-3});
  const SubmitCounts first = s.submit("a", g);
  CHECK(first.added == 6);
  CHECK(first.existing == 0);
  // The same jobs with every default spelled out: same identities.
  std::vector<json> spelled;
  for (const json& j : g) spelled.push_back(job_to_json(job_from_json(j)));
  const SubmitCounts again = s.submit("a", spelled);
  CHECK(again.added == 0);
  CHECK(again.existing == 6);
  CHECK(s.status(std::nullopt).counts.at(JobState::queued) == 6);
  // Duplicates inside one submission are one job.
  const SubmitCounts dup = s.submit("a", {small_job(0.80, 1e-5), small_job(0.80, 1e-5)});
  CHECK(dup.added == 1);
  CHECK(dup.existing == 1);
}

TEST_CASE("more seeds at a sweep's points are runs of the same settings, not a variant", "[store]") {
  TempDir dir;
  ManualClock clock;
  Store s(dir.file("s.db"), &clock);
  s.submit("a", grid({0.79}, {1e-5}));
  auto seeded = [](double phi, double rate, int seed, int n = 16) {
    json j = small_job(phi, rate);
    j["seed"] = seed;
    j["n"] = n;
    return j;
  };
  // Seeds 2 and 3 at the point of seed 1 (the default): accepted.
  CHECK_NOTHROW(refuse_changed_settings(s, "a", {seeded(0.79, 1e-5, 2), seeded(0.79, 1e-5, 3)}));
  s.submit("a", {seeded(0.79, 1e-5, 2), seeded(0.79, 1e-5, 3)});
  CHECK(s.status(std::nullopt).counts.at(JobState::queued) == 3);
  // Another seed with another setting is still another setting, named.
  CHECK_THROWS_WITH(refuse_changed_settings(s, "a", {seeded(0.79, 1e-5, 4, 32)}),
                    Catch::Contains("already has a job at phi 0.79, rate 1e-05 with other settings (n 16 there, 32 "
                                    "here)"));
  // With a variant at the point (--variant skips the check), new seeds of
  // either setting are runs of it.
  s.submit("a", {seeded(0.79, 1e-5, 1, 32)});
  CHECK_NOTHROW(refuse_changed_settings(s, "a", {seeded(0.79, 1e-5, 7, 32), seeded(0.79, 1e-5, 8, 16)}));
  CHECK_THROWS(refuse_changed_settings(s, "a", {seeded(0.79, 1e-5, 9, 64)}));
}

TEST_CASE("the same job under a second sweep name is linked, not duplicated", "[store]") {
  TempDir dir;
  ManualClock clock;
  Store s(dir.file("s.db"), &clock);
  s.submit("a", grid({0.78}, {1e-5, 1e-4}));
  const SubmitCounts b = s.submit("b", grid({0.78, 0.79}, {1e-4}));
  CHECK(b.added == 1);     // (0.79, 1e-4)
  CHECK(b.existing == 1);  // (0.78, 1e-4) already in sweep a
  CHECK(s.sweeps() == std::vector<std::string>{"a", "b"});
  ResultFilter in_b;
  in_b.sweep = "b";
  CHECK(s.results(in_b).size() == 2);
  CHECK(s.results({}).size() == 3);  // three distinct jobs in the file
  // Each sweep counts its own jobs and the ones it shares.
  CHECK(s.status(std::string("a")).counts.at(JobState::queued) == 2);
  CHECK(s.status(std::string("b")).counts.at(JobState::queued) == 2);
  CHECK(s.status(std::nullopt).counts.at(JobState::queued) == 3);
  // Sharing works in either order: a job first submitted by b, then by a.
  CHECK(s.submit("a", {small_job(0.79, 1e-4)}).existing == 1);
  CHECK(s.status(std::string("a")).counts.at(JobState::queued) == 3);
}

TEST_CASE("one bad spec in a submission writes nothing", "[store]") {
  TempDir dir;
  ManualClock clock;
  Store s(dir.file("s.db"), &clock);
  std::vector<json> g = grid({0.78}, {1e-5, 1e-4});
  g.push_back(small_job(1.2, 1e-5));
  CHECK_THROWS_WITH(s.submit("a", g), Catch::Contains("job.phi"));
  CHECK(s.results({}).empty());
  CHECK_FALSE(s.has_sweep("a"));
  CHECK_THROWS_WITH(s.submit("", grid({0.78}, {1e-5})), Catch::Contains("sweep:"));
}

TEST_CASE("lease order: older sweeps first, then higher rates, then lower phi", "[store]") {
  TempDir dir;
  ManualClock clock;
  Store s(dir.file("s.db"), &clock);
  s.submit("old", grid({0.79, 0.78}, {1e-5, 1e-3}));
  clock.advance(1.0);
  s.submit("new", grid({0.78}, {1e-1}));
  std::vector<std::pair<double, double>> order;
  while (auto l = s.lease_next("w", 60.0)) order.emplace_back(l->spec.at("phi"), l->spec.at("rate"));
  const std::vector<std::pair<double, double>> expected = {
      {0.78, 1e-3}, {0.79, 1e-3}, {0.78, 1e-5}, {0.79, 1e-5}, {0.78, 1e-1}};
  CHECK(order == expected);
}

TEST_CASE("a lease marks the job running and increments its attempt", "[store]") {
  TempDir dir;
  ManualClock clock(1000.0);
  Store s(dir.file("s.db"), &clock);
  s.submit("a", {small_job(0.78, 1e-4)});
  const auto l = s.lease_next("w1", 30.0);
  REQUIRE(l);
  CHECK(l->job_id == id_of(small_job(0.78, 1e-4)));
  CHECK(l->attempt == 1);
  CHECK(l->deadline == 1030.0);
  CHECK_FALSE(l->checkpoint);
  CHECK(l->spec == job_to_json(job_from_json(small_job(0.78, 1e-4))));
  const auto row = s.job(l->job_id);
  CHECK(row->state == JobState::running);
  CHECK(row->worker == "w1");
  CHECK_FALSE(s.lease_next("w2", 30.0));  // nothing else queued
}

TEST_CASE("an expired lease re-queues the job, which resumes from its checkpoint", "[store]") {
  TempDir dir;
  ManualClock clock(1000.0);
  Store s(dir.file("s.db"), &clock);
  s.submit("a", {small_job(0.78, 1e-4)});
  const auto l1 = s.lease_next("w1", 30.0);
  REQUIRE(s.store_checkpoint(l1->job_id, 1, 0.7, kBlob));
  clock.advance(29.0);
  CHECK(s.expire_leases().empty());  // deadline 1030 not passed at 1029
  clock.advance(2.0);
  const auto expired = s.expire_leases();
  REQUIRE(expired.size() == 1);
  CHECK(expired[0].job_id == l1->job_id);
  CHECK(expired[0].worker == "w1");
  CHECK(expired[0].has_checkpoint);
  CHECK(s.job(l1->job_id)->state == JobState::queued);
  const auto l2 = s.lease_next("w2", 30.0);
  REQUIRE(l2);
  CHECK(l2->attempt == 2);
  REQUIRE(l2->checkpoint);
  CHECK(*l2->checkpoint == kBlob);
  CHECK(l2->checkpoint_strain == 0.7);
}

TEST_CASE("renewing keeps a lease alive and records progress", "[store]") {
  TempDir dir;
  ManualClock clock(1000.0);
  Store s(dir.file("s.db"), &clock);
  s.submit("a", {small_job(0.78, 1e-4)});
  const auto l = s.lease_next("w1", 30.0);
  clock.advance(20.0);
  REQUIRE(s.renew(l->job_id, 1, progress(0.9), 30.0));
  clock.advance(20.0);  // 40 s after the lease, 20 s after the renew
  CHECK(s.expire_leases().empty());
  const auto row = s.job(l->job_id);
  CHECK(row->lease_deadline == 1050.0);
  CHECK(row->progress.strain == 0.9);
  CHECK(row->progress.phase == "measuring");
  CHECK(row->progress.rel_error == 0.05);
}

TEST_CASE("messages from a stale attempt are refused and change nothing", "[store]") {
  TempDir dir;
  ManualClock clock(1000.0);
  Store s(dir.file("s.db"), &clock);
  const json spec = small_job(0.78, 1e-4);
  s.submit("a", {spec});
  const auto l1 = s.lease_next("w1", 30.0);
  REQUIRE(s.store_checkpoint(l1->job_id, 1, 0.5, kBlob));
  clock.advance(31.0);
  s.expire_leases();
  const auto l2 = s.lease_next("w2", 30.0);
  REQUIRE(l2->attempt == 2);
  const JobRow before = *s.job(l1->job_id);
  const auto events_before = s.events().size();
  clock.advance(1.0);

  const Verdict r = s.renew(l1->job_id, 1, progress(1.5), 30.0);
  CHECK_FALSE(r);
  CHECK(r.reason == "stale attempt 1 (current 2)");
  CHECK_FALSE(s.store_checkpoint(l1->job_id, 1, 1.5, Blob{9, 9}));
  CHECK_FALSE(s.complete(l1->job_id, 1, result_for(spec)));
  CHECK_FALSE(s.fail(l1->job_id, 1, "crash"));
  CHECK_FALSE(s.release(l1->job_id, 1, "stopping"));
  // A future attempt is as stale as a past one.
  CHECK_FALSE(s.renew(l1->job_id, 3, progress(1.5), 30.0));

  const JobRow after = *s.job(l1->job_id);
  CHECK(after.state == JobState::running);
  CHECK(after.attempt == 2);
  CHECK(after.worker == "w2");
  CHECK(after.updated == before.updated);
  CHECK(after.progress.strain == before.progress.strain);
  CHECK(s.checkpoint(l1->job_id)->blob == kBlob);
  CHECK_FALSE(s.result_json(l1->job_id));
  CHECK(s.events().size() == events_before);
  // The current attempt still works.
  CHECK(s.complete(l2->job_id, 2, result_for(spec)));
}

TEST_CASE("a result delivered twice is one completion", "[store]") {
  TempDir dir;
  ManualClock clock(1000.0);
  Store s(dir.file("s.db"), &clock);
  const json spec = small_job(0.78, 1e-4);
  s.submit("a", {spec});
  const auto l = s.lease_next("w1", 30.0);
  const std::string result = result_for(spec, 3.0e-4);
  const Verdict first = s.complete(l->job_id, 1, result);
  CHECK(first);
  CHECK(first.reason.empty());
  clock.advance(5.0);
  const Verdict second = s.complete(l->job_id, 1, result);
  CHECK(second);  // acknowledged again, so the worker stops resending
  CHECK(second.reason == "duplicate");
  CHECK(count_events(s, "complete") == 1);
  CHECK(s.job(l->job_id)->state == JobState::done);
  CHECK(s.status(std::nullopt).completed_in_window == 1);
  // No queued job appears, no second lease of a done job.
  CHECK_FALSE(s.lease_next("w2", 30.0));
}

TEST_CASE("a result that does not parse or validate is refused and changes nothing", "[store]") {
  TempDir dir;
  ManualClock clock(1000.0);
  Store s(dir.file("s.db"), &clock);
  const json spec = small_job(0.78, 1e-4);
  s.submit("a", {spec});
  const auto l = s.lease_next("w1", 30.0);

  const Verdict garbage = s.complete(l->job_id, 1, "{not json");
  CHECK_FALSE(garbage);
  CHECK(garbage.reason == "result: not valid JSON");

  json missing = json::parse(result_for(spec));
  missing.erase("status");
  const Verdict v = s.complete(l->job_id, 1, missing.dump());
  CHECK_FALSE(v);
  CHECK_THAT(v.reason, Catch::Contains("result"));

  json bad_job = json::parse(result_for(spec));
  bad_job["job"]["phi"] = 1.5;
  CHECK_FALSE(s.complete(l->job_id, 1, bad_job.dump()));

  // A valid result of another job (phi 0.79) is not this job's result.
  const Verdict other = s.complete(l->job_id, 1, result_for(small_job(0.79, 1e-4)));
  CHECK_FALSE(other);
  CHECK_THAT(other.reason, Catch::Contains("do not match"));

  CHECK(s.job(l->job_id)->state == JobState::running);
  CHECK_FALSE(s.result_json(l->job_id));

  const Verdict unknown = s.complete(std::string(64, 'f'), 1, result_for(spec));
  CHECK_FALSE(unknown);
  CHECK_THAT(unknown.reason, Catch::StartsWith("unknown job"));
}

TEST_CASE("results carry the headline observables as columns", "[store]") {
  TempDir dir;
  ManualClock clock(1000.0);
  Store s(dir.file("s.db"), &clock);
  const json spec = small_job(0.78, 1e-4);
  s.submit("a", {spec, small_job(0.79, 1e-4)});
  const auto l = s.lease_next("w1", 30.0);
  REQUIRE(l->spec.at("phi") == 0.78);
  REQUIRE(s.complete(l->job_id, 1, result_for(spec, 2.0e-4)));
  const auto rows = s.results({});
  REQUIRE(rows.size() == 2);
  const ResultRow& done = rows[0];
  CHECK(done.state == JobState::done);
  CHECK(done.has_result);
  CHECK(done.status == "converged");
  CHECK(done.observables.at("sigma").first == 2.0e-4);
  CHECK(done.observables.at("sigma").second == Approx(4.0e-6));
  CHECK(done.observables.at("eta").first == Approx(2.0));
  CHECK(done.observables.at("z").first == 3.1);
  CHECK(done.observables.count("closure") == 0);  // not in this result
  CHECK_FALSE(rows[1].has_result);
  ResultFilter f;
  f.state = JobState::done;
  CHECK(s.results(f).size() == 1);
  f = {};
  f.phi = 0.79;
  REQUIRE(s.results(f).size() == 1);
  CHECK(s.results(f)[0].state == JobState::queued);
  // The full JSON is kept for everything that is not a column.
  CHECK(json::parse(*s.result_json(l->job_id)) == json::parse(result_for(spec, 2.0e-4)));
}

TEST_CASE("an unstable result fails the job with its reason, final", "[store]") {
  TempDir dir;
  ManualClock clock(1000.0);
  Store s(dir.file("s.db"), &clock);
  const json spec = small_job(0.78, 1e-4);
  s.submit("a", {spec});
  const auto l = s.lease_next("w1", 30.0);
  REQUIRE(s.complete(l->job_id, 1, result_for(spec, 1e-4, Status::unstable)));
  const auto row = s.job(l->job_id);
  CHECK(row->state == JobState::failed);
  CHECK(row->reason == "overlap above max_overlap at strain 0.7");
  CHECK(s.resume(std::nullopt).empty());  // failed is not interrupted
  CHECK_FALSE(s.lease_next("w1", 30.0));
}

TEST_CASE("fail is final and keeps its reason, release puts the job back", "[store]") {
  TempDir dir;
  ManualClock clock(1000.0);
  Store s(dir.file("s.db"), &clock);
  s.submit("a", {small_job(0.78, 1e-4), small_job(0.79, 1e-4)});
  const auto a = s.lease_next("w1", 30.0);
  const auto b = s.lease_next("w2", 30.0);
  REQUIRE(s.fail(a->job_id, 1, "job.init.from_file: cannot open"));
  CHECK(s.fail(a->job_id, 1, "job.init.from_file: cannot open").reason == "duplicate");
  CHECK(s.job(a->job_id)->reason == "job.init.from_file: cannot open");
  REQUIRE(s.release(b->job_id, 1, "worker stopping"));
  CHECK(s.job(b->job_id)->state == JobState::queued);
  const auto again = s.lease_next("w3", 30.0);
  REQUIRE(again);
  CHECK(again->job_id == b->job_id);
  CHECK(again->attempt == 2);
}

TEST_CASE("cancel stops queued and running jobs, a cancelled job's result is refused", "[store]") {
  TempDir dir;
  ManualClock clock(1000.0);
  Store s(dir.file("s.db"), &clock);
  const json spec = small_job(0.78, 1e-3);
  s.submit("a", {spec, small_job(0.78, 1e-5)});
  s.submit("other", {small_job(0.5, 1e-5)});
  const auto l = s.lease_next("w1", 30.0);
  REQUIRE(l->job_id == id_of(spec));
  CHECK(s.cancel("a") == 2);
  CHECK_FALSE(s.complete(l->job_id, 1, result_for(spec)));
  CHECK(s.renew(l->job_id, 1, progress(1.0), 30.0).reason == "job is cancelled");
  CHECK(s.status(std::string("a")).counts.at(JobState::cancelled) == 2);
  CHECK(s.status(std::string("other")).counts.at(JobState::queued) == 1);
  CHECK_THROWS_WITH(s.cancel("nope"), Catch::Contains("no sweep named \"nope\""));

  // resume re-queues the cancelled jobs; the next lease is attempt 2.
  CHECK(s.resume(std::string("a")).size() == 2);
  const auto l2 = s.lease_next("w2", 30.0);
  CHECK(l2->job_id == id_of(spec));
  CHECK(l2->attempt == 2);
}

TEST_CASE("resume re-queues running jobs only when their lease is gone or when told", "[store]") {
  TempDir dir;
  ManualClock clock(1000.0);
  Store s(dir.file("s.db"), &clock);
  s.submit("a", {small_job(0.78, 1e-4)});
  const auto l = s.lease_next("w1", 30.0);
  CHECK(s.resume(std::nullopt).empty());  // lease still holds: a worker may be on it
  const auto forced = s.resume(std::nullopt, /*include_live_leases=*/true);
  REQUIRE(forced.size() == 1);
  CHECK(forced[0].attempt == 1);
  CHECK(s.job(l->job_id)->state == JobState::queued);
}

TEST_CASE("extend re-queues done jobs with a tighter error target, same id, from the final state", "[store]") {
  TempDir dir;
  ManualClock clock(1000.0);
  Store s(dir.file("s.db"), &clock);
  const json spec = small_job(0.78, 1e-4);
  s.submit("a", {spec, small_job(0.79, 1e-4)});
  const auto l = s.lease_next("w1", 30.0);
  const Blob final_state = {7, 7, 7};
  REQUIRE(s.complete(l->job_id, 1, result_for(spec), &final_state));

  CHECK(s.extend(std::string("a"), {}, 0.005) == 1);  // the queued one is not done: untouched
  const auto row = s.job(l->job_id);
  CHECK(row->state == JobState::queued);
  const auto l2 = s.lease_next("w1", 30.0);
  REQUIRE(l2->job_id == l->job_id);  // identity kept
  CHECK(l2->attempt == 2);
  CHECK(l2->spec.at("run").at("rel_error") == 0.005);
  CHECK(l2->spec.at("run").at("strain_max") == 2.0);
  REQUIRE(l2->checkpoint);
  CHECK(*l2->checkpoint == final_state);
  // The original spec resubmitted is the same job, not a new one.
  CHECK(s.submit("a", {spec}).existing == 1);

  // Not tighter than now: nothing to do. Bad targets are refused.
  REQUIRE(s.complete(l2->job_id, 2, result_for(spec)));
  CHECK(s.extend(std::nullopt, {l->job_id.substr(0, 8)}, 0.01) == 0);
  CHECK_THROWS_WITH(s.extend(std::string("a"), {}, 0.0), Catch::Contains("extend.rel_error"));
  CHECK_THROWS_WITH(s.extend(std::nullopt, {"abcdef0123"}, 0.01), Catch::Contains("unknown job id"));
}

TEST_CASE("two connections to one file see each other's commits", "[store]") {
  TempDir dir;
  ManualClock clock(1000.0);
  Store scheduler(dir.file("s.db"), &clock);
  Store command(dir.file("s.db"), &clock);
  CHECK(scheduler.queued_count() == 0);
  command.submit("a", {small_job(0.78, 1e-4)});
  CHECK(scheduler.queued_count() == 1);
  CHECK(scheduler.lease_next("w", 30.0));
  CHECK(command.status(std::nullopt).counts.at(JobState::running) == 1);
}

TEST_CASE("a job's events tell its history in order", "[store]") {
  TempDir dir;
  ManualClock clock(1000.0);
  Store s(dir.file("s.db"), &clock);
  const json spec = small_job(0.78, 1e-4);
  s.submit("a", {spec, small_job(0.79, 1e-4)});
  const auto l = s.lease_next("w1", 30.0);
  REQUIRE(s.store_checkpoint(l->job_id, 1, 0.5, kBlob));
  s.log_event(l->job_id, "retry-halve-dt", "dt 0.05 -> 0.025");
  REQUIRE(s.complete(l->job_id, 1, result_for(spec)));
  std::vector<std::string> kinds;
  for (const Event& e : s.job_events(l->job_id)) kinds.push_back(e.kind);
  CHECK(kinds == std::vector<std::string>{"lease", "checkpoint", "retry-halve-dt", "complete"});
  const auto retry = s.job_events(l->job_id, "retry-halve-dt");
  REQUIRE(retry.size() == 1);
  CHECK(retry[0].text == "dt 0.05 -> 0.025");
  CHECK(s.job_events(id_of(small_job(0.79, 1e-4))).empty());
}
