// The warm-start hand-over as data: the runner gives a finished job's final
// configuration (RunHooks::on_final_state), the worker sends it as extended
// XYZ text with the result (docs/protocol.md `result.final_state`), and the
// next job of its chain starts from that text (run_job's `start`), with no
// file and no engine code on the scheduler's side.
#include <catch2/catch.hpp>

#include <sstream>
#include <string>

#include "tests/unit/warm_start_fixture.h"
#include "worker/io/xyz.h"
#include "worker/run/job_runner.h"

using rheo::test::chain_job;

namespace {

// The final state as its worker would send it.
std::string final_state_text(const rheo::JobSpec& job, rheo::Result* result, rheo::Configuration* state) {
  rheo::RunHooks hooks;
  hooks.on_final_state = [&](const rheo::Configuration& c) { *state = c; };
  *result = rheo::run_job(job, hooks);
  std::ostringstream out;
  rheo::io::write_xyz(out, *state);
  return out.str();
}

}  // namespace

TEST_CASE("a finished job's final state is the next job's initial state, bit for bit, through its XYZ text") {
  const rheo::JobSpec source = chain_job(1e-2);
  rheo::Result r;
  rheo::Configuration c;
  const std::string text = final_state_text(source, &r, &c);
  REQUIRE(r.status == rheo::Status::budget_exhausted);
  CHECK(c.size() == source.n);
  CHECK(c.strain == Approx(r.strain).epsilon(1e-12));  // the state where the source stopped

  std::istringstream in(text);
  const rheo::Configuration back = rheo::io::read_xyz(in, "final state");
  REQUIRE(back.size() == c.size());
  for (int i = 0; i < c.size(); ++i) {
    CHECK(back.x[i] == c.x[i]);  // 17 significant digits: the same bits
    CHECK(back.ux[i] == c.ux[i]);
    CHECK(back.omega[i] == c.omega[i]);
  }

  // The next job of the chain (lower rate) runs from it: its strain begins at
  // the source's (0.3) and its own budget of 0.3 comes on top.
  const rheo::Result w = rheo::run_job(chain_job(1e-3), {}, nullptr, &back);
  INFO(w.reason);
  CHECK(w.status == rheo::Status::budget_exhausted);
  CHECK(w.strain == Approx(c.strain + 0.3).epsilon(1e-6));
  // The same start gives the same bits (a re-lease sends the same text).
  const rheo::Result again = rheo::run_job(chain_job(1e-3), {}, nullptr, &back);
  CHECK(again.observables.at("sigma").mean == w.observables.at("sigma").mean);
  CHECK(again.steps == w.steps);
}

TEST_CASE("no final state from a run that was interrupted or blew up") {
  rheo::RunHooks hooks;
  bool given = false;
  hooks.on_final_state = [&](const rheo::Configuration&) { given = true; };
  hooks.should_stop = [] { return true; };
  const rheo::Result r = rheo::run_job(chain_job(1e-2), hooks);
  CHECK(r.reason == "interrupted");
  CHECK_FALSE(given);
}

TEST_CASE("a start that does not fit the job is refused with the reason, not silently used") {
  rheo::Result r;
  rheo::Configuration c;
  (void)final_state_text(chain_job(1e-2), &r, &c);
  rheo::JobSpec other = chain_job(1e-3);
  other.n = c.size() + 4;
  const rheo::Result w = rheo::run_job(other, {}, nullptr, &c);
  CHECK(w.status == rheo::Status::invalid);
  CHECK(w.reason.find("particles, job n = ") != std::string::npos);
}
