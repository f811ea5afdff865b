// Warm start at dispatch (scheduler/warm_start_dispatch.h) on a real SQLite
// store: the second job of a phi chain goes out with init.from_file at the
// first job's final state, a re-lease gets the same start, and a job with no
// finished neighbour goes out cold.
#include <catch2/catch.hpp>


#include <filesystem>

#include "common/job_json.h"
#include "common/result_json.h"
#include "scheduler/store.h"
#include "scheduler/warm_start_dispatch.h"
#include "tests/unit/test_store_fixture.h"
#include "tests/unit/warm_start_fixture.h"
#include "worker/run/job_runner.h"

namespace fs = std::filesystem;

namespace {

nlohmann::json small_job(double rate) { return rheo::job_to_json(rheo::test::chain_job(rate)); }

// Runs a leased job like a worker would and stores its result with the final state.
void run_and_complete(rheo::Store& store, const rheo::Lease& lease, const nlohmann::json& spec) {
  rheo::Blob final_state;
  rheo::RunHooks hooks;
  hooks.on_checkpoint = [&](const rheo::Blob& b, const rheo::Progress&) { final_state = b; };
  const rheo::Result r = rheo::run_job(rheo::job_from_json(spec), hooks);
  REQUIRE(store.complete(lease.job_id, lease.attempt, rheo::result_to_json(r).dump(), &final_state));
}

}  // namespace

TEST_CASE("the next job of a phi chain starts from the previous job's final state") {
  rheo::test::TempDir dir;
  rheo::Store store((dir.path / "s.db").string());
  store.submit("ws", {small_job(1e-2), small_job(1e-3)});
  const std::string states = (dir.path / "warm").string();

  auto first = store.lease_next("w1", 60.0);  // higher rate first (store queue order)
  REQUIRE(first);
  const nlohmann::json first_spec = rheo::warm_start::warm_start_spec(store, *first, first->spec, states);
  CHECK(first_spec == first->spec);  // nothing finished yet: cold
  run_and_complete(store, *first, first_spec);

  auto second = store.lease_next("w1", 60.0);
  REQUIRE(second);
  CHECK(second->spec["rate"].get<double>() == 1e-3);
  const nlohmann::json warm = rheo::warm_start::warm_start_spec(store, *second, second->spec, states);
  const std::string path = warm["init"]["from_file"].get<std::string>();
  CHECK(fs::exists(path));
  CHECK(store.job_events(second->job_id, rheo::warm_start::kWarmStartEvent).size() == 1);
  const rheo::Result r = rheo::run_job(rheo::job_from_json(warm));
  CHECK(r.status == rheo::Status::budget_exhausted);
  CHECK(r.strain > 0.3 + 0.29);  // continued from the source's final strain (0.3), plus its own 0.3

  // The same job leased again (say its worker died) gets the same start,
  // without a second event.
  rheo::Lease again = *second;
  again.checkpoint = rheo::Blob{1, 2, 3};
  const nlohmann::json again_spec = rheo::warm_start::warm_start_spec(store, again, second->spec, states);
  CHECK(again_spec["init"]["from_file"] == path);
  CHECK(store.job_events(second->job_id, rheo::warm_start::kWarmStartEvent).size() == 1);
}

TEST_CASE("a job whose spec names its own initial state, or that has no neighbour above it, goes out unchanged") {
  rheo::test::TempDir dir;
  rheo::Store store((dir.path / "s.db").string());
  nlohmann::json own = small_job(1e-3);
  own["init"]["from_file"] = "/data/my_start.xyz";
  store.submit("ws", {own});
  auto lease = store.lease_next("w1", 60.0);
  REQUIRE(lease);
  CHECK(rheo::warm_start::warm_start_spec(store, *lease, lease->spec, (dir.path / "warm").string()) == lease->spec);
}
