// The warm-start hand-over (scheduler/warm_start_state.h): the final
// checkpoint of a finished job becomes the initial state of the next job of
// its chain, through the XYZ file the runner reads as init.from_file.
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include "scheduler/warm_start.h"
#include "scheduler/warm_start_state.h"
#include "tests/unit/warm_start_fixture.h"
#include "worker/run/job_runner.h"

using rheo::test::chain_job;

TEST_CASE("a finished job's final checkpoint is the next job's initial state, bit for bit") {
  const rheo::JobSpec source = chain_job(1e-2);
  rheo::Blob final_state;
  rheo::RunHooks hooks;
  hooks.on_checkpoint = [&](const rheo::Blob& b, const rheo::Progress&) { final_state = b; };
  const rheo::Result r = rheo::run_job(source, hooks);
  REQUIRE(r.status == rheo::Status::budget_exhausted);
  REQUIRE_FALSE(final_state.empty());

  const rheo::Configuration c = rheo::warm_start::final_configuration(source, final_state);
  CHECK(c.size() == source.n);
  CHECK(c.strain == Approx(r.strain).epsilon(1e-12));  // the state where the source stopped

  const std::string path = std::string(RHEO_BINARY_DIR) + "/test_warm_start_state.xyz";
  rheo::warm_start::write_initial_state(path, c);
  const rheo::Configuration back = rheo::io::read_xyz_file(path);
  REQUIRE(back.size() == c.size());
  for (int i = 0; i < c.size(); ++i) {
    CHECK(back.x[i] == c.x[i]);  // 17 significant digits: the same bits
    CHECK(back.ux[i] == c.ux[i]);
    CHECK(back.omega[i] == c.omega[i]);
  }

  // The next job of the chain (lower rate) runs from it.
  const rheo::JobSpec next = rheo::warm_start::with_initial_state(chain_job(1e-3), path);
  const rheo::Result w = rheo::run_job(next);
  std::remove(path.c_str());
  INFO(w.reason);
  CHECK(w.status == rheo::Status::budget_exhausted);
  CHECK(w.strain == Approx(c.strain + 0.3).epsilon(1e-6));  // it continued from the source's strain
}

TEST_CASE("a checkpoint of another job is refused, not silently used") {
  const rheo::JobSpec source = chain_job(1e-2);
  rheo::Blob final_state;
  rheo::RunHooks hooks;
  hooks.on_checkpoint = [&](const rheo::Blob& b, const rheo::Progress&) { final_state = b; };
  (void)rheo::run_job(source, hooks);
  REQUIRE_FALSE(final_state.empty());
  rheo::JobSpec other = source;
  other.phi = 0.79;
  CHECK_THROWS_AS(rheo::warm_start::final_configuration(other, final_state), std::runtime_error);
}
