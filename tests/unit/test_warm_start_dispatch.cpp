// Warm start at dispatch (scheduler/warm_start_dispatch.h) on a real SQLite
// store: the second job of a phi chain goes out with the first job's final
// state (the XYZ text stored with its result) as its start, recorded on the
// job; a re-lease gets the same start even after the source changed; a job
// with no finished neighbour, or its own init.from_file, goes out cold.
#include <catch2/catch.hpp>

#include <sstream>

#include "common/job_json.h"
#include "common/result_json.h"
#include "scheduler/sqlite_db.h"
#include "scheduler/store.h"
#include "scheduler/warm_start_dispatch.h"
#include "tests/unit/test_store_fixture.h"
#include "tests/unit/warm_start_fixture.h"
#include "worker/io/xyz.h"
#include "worker/run/job_runner.h"

namespace {

nlohmann::json small_job(double rate) { return rheo::job_to_json(rheo::test::chain_job(rate)); }

// Runs a leased job like a worker would (from `start` when given) and stores
// its result with the final state's XYZ text, as the broker does.
rheo::Result run_and_complete(rheo::Store& store, const rheo::Lease& lease, const nlohmann::json& spec,
                              const std::optional<std::string>& start = std::nullopt) {
  std::string final_state;
  rheo::RunHooks hooks;
  hooks.on_final_state = [&](const rheo::Configuration& c) {
    std::ostringstream out;
    rheo::io::write_xyz(out, c);
    final_state = out.str();
  };
  std::optional<rheo::Configuration> c;
  if (start) {
    std::istringstream in(*start);
    c = rheo::io::read_xyz(in, "start");
  }
  const rheo::Result r = rheo::run_job(rheo::job_from_json(spec), hooks, nullptr, c ? &*c : nullptr);
  REQUIRE_FALSE(final_state.empty());
  REQUIRE(store.complete(lease.job_id, lease.attempt, rheo::result_to_json(r).dump(), nullptr, &final_state));
  return r;
}

}  // namespace

TEST_CASE("the next job of a phi chain starts from the previous job's final state") {
  rheo::test::TempDir dir;
  rheo::Store store((dir.path / "s.db").string());
  store.submit("ws", {small_job(1e-2), small_job(1e-3)}, /*warm_start=*/true);

  auto first = store.lease_next("w1", 60.0);  // higher rate first (store queue order)
  REQUIRE(first);
  const auto cold = rheo::warm_start::start_for(store, *first, first->spec);
  CHECK(cold.spec == first->spec);  // nothing finished yet: cold
  CHECK_FALSE(cold.configuration);
  CHECK(cold.source_id.empty());
  run_and_complete(store, *first, cold.spec);
  const std::optional<std::string> source_state = store.final_state(first->job_id);
  REQUIRE(source_state);

  auto second = store.lease_next("w1", 60.0);
  REQUIRE(second);
  CHECK(second->spec["rate"].get<double>() == 1e-3);
  const auto warm = rheo::warm_start::start_for(store, *second, second->spec);
  CHECK(warm.spec == second->spec);  // the spec is unchanged: the start travels beside it
  CHECK(warm.source_id == first->job_id);
  REQUIRE(warm.configuration);
  CHECK(*warm.configuration == *source_state);
  const auto events = store.job_events(second->job_id, "warm-start");
  REQUIRE(events.size() == 1);
  CHECK(events[0].text == "from " + first->job_id);
  const rheo::Result r = run_and_complete(store, *second, warm.spec, warm.configuration);
  CHECK(r.status == rheo::Status::budget_exhausted);
  CHECK(r.strain > 0.3 + 0.29);  // continued from the source's final strain (0.3), plus its own 0.3

  // The same job leased again (say its worker died) gets the same start,
  // without a second record, even after its source's final state changed
  // (the source extended and finished again).
  {
    rheo::Db db((dir.path / "s.db").string());
    db.prepare("UPDATE final_states SET xyz = ? WHERE job_id = ?").bind(1, rheo::Blob{'3', '6', '\n'}).bind(2, first->job_id).run();
  }
  const auto same = rheo::warm_start::start_for(store, *second, second->spec);
  REQUIRE(same.configuration);
  CHECK(*same.configuration == *source_state);
  CHECK(store.job_events(second->job_id, "warm-start").size() == 1);
}

TEST_CASE("a job whose spec names its own initial state, or that has no neighbour above it, goes out unchanged") {
  rheo::test::TempDir dir;
  rheo::Store store((dir.path / "s.db").string());
  nlohmann::json own = small_job(1e-3);
  own["init"]["from_file"] = "/data/my_start.xyz";
  store.submit("ws", {own});
  auto lease = store.lease_next("w1", 60.0);
  REQUIRE(lease);
  const auto s = rheo::warm_start::start_for(store, *lease, lease->spec);
  CHECK(s.spec == lease->spec);
  CHECK_FALSE(s.configuration);
  CHECK_FALSE(store.warm_start_of(lease->job_id));
}

TEST_CASE("a source finished without a final state (an older worker) is no source: the job starts cold") {
  rheo::test::TempDir dir;
  rheo::Store store((dir.path / "s.db").string());
  store.submit("ws", {small_job(1e-2), small_job(1e-3)}, /*warm_start=*/true);
  auto first = store.lease_next("w1", 60.0);
  REQUIRE(first);
  REQUIRE(store.complete(first->job_id, first->attempt,
                         rheo::test::result_for(first->spec, 2e-4, rheo::Status::budget_exhausted)));
  auto second = store.lease_next("w1", 60.0);
  REQUIRE(second);
  const auto s = rheo::warm_start::start_for(store, *second, second->spec);
  CHECK_FALSE(s.configuration);
  CHECK(s.source_id.empty());
  // Recording one by hand is refused the same way, and nothing is written.
  const rheo::Verdict v = store.record_warm_start(second->job_id, second->attempt, first->job_id);
  CHECK_FALSE(v);
  CHECK(v.reason == "source " + first->job_id + " has no final state");
  CHECK_FALSE(store.warm_start_of(second->job_id));
}
