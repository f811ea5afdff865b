// The job runner (worker/run/job_runner.h): how a run ends, and the promise
// that a job gives the same bits however it is interrupted (README.md
// "Promises"). Small, fast jobs: N = 64, rate 1e-2, a few strain
// units, each well under a second.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/job_json.h"
#include "common/result_json.h"
#include "tests/unit/runner_fixture.h"
#include "worker/io/xyz.h"
#include "worker/run/job_runner.h"

using nlohmann::json;
using namespace rheo;
using rheo::test::comparable;
using rheo::test::interrupted_at;
using rheo::test::small_job;

TEST_CASE("the same job twice gives the same result bits", "[runner]") {
  const JobSpec job = small_job();
  const Result a = run_job(job), b = run_job(job);
  CHECK(a.status == Status::budget_exhausted);  // rel_error 1e-4 is out of reach
  CHECK(a.steps == 4000);                        // strain 2 / (rate 1e-2 * dt 0.05)
  CHECK(comparable(a) == comparable(b));
  CHECK(a.observables.at("sigma").mean == b.observables.at("sigma").mean);
}

TEST_CASE("an interrupted and resumed job gives the bits of one never interrupted", "[runner]") {
  const JobSpec job = small_job();
  const Result whole = run_job(job);

  // should_stop is polled every 50 steps; sampling is every 20 steps, so
  // these interruptions fall in the transient, in the measurement, and in
  // the middle of a sampling interval.
  for (int k : {3, 17, 51}) {
    INFO("interrupted at poll " << k);
    Result first;
    const Blob blob = interrupted_at(job, k, nullptr, &first);
    REQUIRE_FALSE(blob.empty());
    CHECK(first.status == Status::budget_exhausted);
    CHECK(first.reason == "interrupted");
    CHECK(first.steps == 50 * k);
    const Result resumed = run_job(job, {}, &blob);
    CHECK(comparable(resumed) == comparable(whole));
  }

  // Twice in a row: interrupted, resumed, interrupted again, resumed.
  const Blob b1 = interrupted_at(job, 10, nullptr);
  const Blob b2 = interrupted_at(job, 20, &b1);
  const Result resumed = run_job(job, {}, &b2);
  CHECK(comparable(resumed) == comparable(whole));
  CHECK(resumed.wall_s > 0.0);
}

TEST_CASE("a tiny strain budget ends budget_exhausted with the steps it allows", "[runner]") {
  JobSpec job = small_job();
  job.run.strain_max = 0.05;
  job.run.strain_transient_min = 0.0;
  const Result r = run_job(job);
  CHECK(r.status == Status::budget_exhausted);
  CHECK_FALSE(r.target_met);
  CHECK(r.steps == 100);  // 0.05 / 5e-4
  CHECK(r.strain == Approx(0.05).epsilon(1e-9));
  CHECK(r.reason.empty());

  job.run.strain_max = 2.0;
  job.run.steps_max = 30;  // the step budget binds first
  CHECK(run_job(job).steps == 30);
}

TEST_CASE("a loose error target is met and stops the run early", "[runner]") {
  JobSpec job = small_job();
  job.run.rel_error = 0.2;
  job.run.strain_max = 20.0;
  const Result r = run_job(job);
  REQUIRE(r.status == Status::converged);
  CHECK(r.target_met);
  CHECK(r.strain < 20.0);
  CHECK(r.steady_state_strain >= job.run.strain_transient_min);
  const Estimate& s = r.observables.at("sigma");
  CHECK(s.mean > 0.0);  // gdot > 0 shears the packing forward
  CHECK(s.stderr_ <= 0.2 * s.mean);
  CHECK(s.n_eff >= 20.0);  // 10 batches of 8 tau_int: n_eff ~ 40 at the shortest (docs/result.md)
}

TEST_CASE("an absurd timestep ends unstable with a reason and no garbage numbers", "[runner]") {
  JobSpec job = small_job();
  job.phi = 0.85;
  job.numerics.dt = 1.0;
  Blob last_good;
  RunHooks hooks;
  hooks.on_checkpoint = [&](const Blob& b, const Progress&) { last_good = b; };
  const Result r = run_job(job, hooks);
  REQUIRE(r.status == Status::unstable);
  INFO(r.reason);
  CHECK(r.reason.find("at strain") != std::string::npos);
  CHECK(r.reason.find("particle") != std::string::npos);
  CHECK(r.observables.empty());
  CHECK_NOTHROW(result_to_json(r));  // the writer refuses NaN and infinity
  CHECK(std::isfinite(r.strain));
  // The last good state is handed over, and it is a valid checkpoint of this
  // job: resumed, the same blow-up happens again at the same strain.
  REQUIRE_FALSE(last_good.empty());
  const Result again = run_job(job, {}, &last_good);
  CHECK(again.status == Status::unstable);
  CHECK(again.reason == r.reason);
}

TEST_CASE("a checkpoint that is corrupt or from another job gives status invalid", "[runner]") {
  const JobSpec job = small_job();
  Blob blob = interrupted_at(job, 5, nullptr);
  REQUIRE(blob.size() > 100);

  JobSpec other = job;
  other.seed = 6;
  const Result foreign = run_job(other, {}, &blob);
  CHECK(foreign.status == Status::invalid);
  CHECK(foreign.reason.rfind("checkpoint: belongs to another job", 0) == 0);

  // Another sampling interval would give a series with two spacings.
  JobSpec resampled = job;
  resampled.run.sample_strain = 0.02;
  CHECK(run_job(resampled, {}, &blob).status == Status::invalid);

  blob[blob.size() / 2] ^= 0x01;
  const Result corrupt = run_job(job, {}, &blob);
  CHECK(corrupt.status == Status::invalid);
  CHECK(corrupt.reason == "checkpoint: checksum mismatch");
}

TEST_CASE("an empty observables list integrates to the budget without sampling", "[runner]") {
  JobSpec job = small_job();
  job.observables.clear();
  const Result r = run_job(job);
  CHECK(r.status == Status::budget_exhausted);
  CHECK(r.steps == 4000);
  CHECK(r.observables.empty());
  CHECK(r.notes.at("integrate_only") == "true");
}

TEST_CASE("only the requested groups are reported, sigma always", "[runner]") {
  JobSpec job = small_job();
  job.observables = {"contacts"};
  const Result r = run_job(job);
  CHECK(r.observables.count("sigma") == 1);
  CHECK(r.observables.count("z") == 1);
  CHECK(r.observables.count("rattler_fraction") == 1);
  CHECK(r.observables.count("p") == 0);
  CHECK(r.observables.count("gamma_total") == 0);
  CHECK(r.observables.count("delta_v") == 0);
  // z = 2 N_contacts / N lies between 0 and the hexagonal maximum 6.
  CHECK(r.observables.at("z").mean > 0.0);
  CHECK(r.observables.at("z").mean < 6.0);

  job.observables = {"flow", "contacts", "dissipation", "velocities"};
  const Result all = run_job(job);
  for (const char* name : {"sigma", "p", "eta", "mu_m", "pxx", "pyy", "pxy", "pyx", "z", "z_nr", "sliding_fraction",
                           "rattler_fraction", "gamma_total", "gamma_visc", "gamma_fric", "gamma_slide",
                           "gamma_dashpot", "closure", "delta_v", "delta_omega", "dv_over_domega"}) {
    INFO(name);
    CHECK(all.observables.count(name) == 1);
  }
  // Exact relations between reported estimates (docs/result.md).
  const auto& o = all.observables;
  CHECK(o.at("eta").mean == Approx(o.at("sigma").mean / job.rate).epsilon(1e-12));
  CHECK(o.at("pyx").mean == Approx(-o.at("sigma").mean).epsilon(1e-12));
  CHECK(o.at("p").mean == Approx(0.5 * (o.at("pxx").mean + o.at("pyy").mean)).epsilon(1e-12));
  CHECK(o.at("gamma_fric").mean == Approx(o.at("gamma_total").mean - o.at("gamma_visc").mean).epsilon(1e-9));
}

TEST_CASE("progress reports phases in order and ends with done", "[runner]") {
  const JobSpec job = small_job();
  std::vector<Phase> phases;
  RunHooks hooks;
  hooks.progress_interval_s = 1e9;  // only the forced reports at phase changes
  hooks.on_progress = [&](const Progress& p) {
    if (phases.empty() || phases.back() != p.phase) phases.push_back(p.phase);
  };
  run_job(job, hooks);
  CHECK(phases == std::vector<Phase>{Phase::preparing, Phase::transient, Phase::measuring, Phase::done});
}

TEST_CASE("checkpoints paced by wall time resume to the same bits", "[runner]") {
  const JobSpec job = small_job();
  const Result whole = run_job(job);
  std::vector<Blob> blobs;
  RunHooks hooks;
  hooks.checkpoint_interval_s = 1e-12;  // at every chance: every 50 steps
  hooks.on_checkpoint = [&](const Blob& b, const Progress&) { blobs.push_back(b); };
  const Result r = run_job(job, hooks);
  CHECK(comparable(r) == comparable(whole));  // checkpointing changes nothing
  // 4000 steps / 50, plus the final state.
  REQUIRE(blobs.size() == 81);
  for (std::size_t k : {std::size_t{1}, blobs.size() / 2, blobs.size() - 2}) {
    INFO("checkpoint " << k);
    CHECK(comparable(run_job(job, {}, &blobs[k])) == comparable(whole));
  }
}

TEST_CASE("a finished job extended to a longer budget gives the bits of the longer job", "[runner]") {
  JobSpec shorter = small_job();
  shorter.run.strain_max = 1.0;
  Blob final_state;
  RunHooks hooks;
  hooks.on_checkpoint = [&](const Blob& b, const Progress&) { final_state = b; };
  const Result first = run_job(shorter, hooks);
  REQUIRE(first.status == Status::budget_exhausted);
  REQUIRE_FALSE(final_state.empty());

  const JobSpec longer = small_job();  // strain_max 2: only `run` differs
  CHECK(comparable(run_job(longer, {}, &final_state)) == comparable(run_job(longer)));
}

TEST_CASE("a job asking for a snapshot hands over its last analysed configuration", "[runner]") {
  JobSpec job = small_job();
  job.observables = {"flow", "snapshot"};
  int calls = 0;
  RunHooks hooks;
  hooks.on_snapshot = [&](const Configuration& c) {
    ++calls;
    CHECK(c.size() == job.n);
    CHECK(c.strain > job.run.strain_transient_min);
  };
  run_job(job, hooks);
  CHECK(calls == 1);
  job.observables = {"flow"};
  run_job(job, hooks);
  CHECK(calls == 1);
}

TEST_CASE("at rate 0 the job's strains are read as times", "[runner]") {
  JobSpec job = small_job();
  job.rate = 0.0;
  job.run.strain_max = 5.0;            // time 5 = 100 steps of 0.05
  job.run.strain_transient_min = 1.0;
  job.run.rel_error = 1e-12;           // never met: run to the budget
  const Result r = run_job(job);
  CHECK(r.status == Status::budget_exhausted);
  CHECK(r.steps == 100);
  CHECK(r.strain == 0.0);
  CHECK(r.observables.count("eta") == 0);      // sigma / 0
  CHECK(r.observables.count("closure") == 0);  // (.) / Gamma with Gamma = 0
  CHECK(r.observables.count("p") == 1);
}

TEST_CASE("a job can start from a configuration file, and a missing one makes it invalid", "[runner]") {
  // The final configuration of one job, written as extended XYZ, starts another.
  JobSpec first = small_job();
  first.observables = {"flow", "snapshot"};
  first.run.strain_max = 1.0;
  Configuration last;
  RunHooks hooks;
  hooks.on_snapshot = [&](const Configuration& c) { last = c; };
  run_job(first, hooks);
  REQUIRE(last.size() == first.n);
  const std::string path = std::string(RHEO_BINARY_DIR) + "/tests/job_runner_start.xyz";
  io::write_xyz_file(path, last);

  JobSpec second = small_job();
  second.init.from_file = path;
  second.run.strain_max = 0.5;
  second.run.strain_transient_min = 0.1;
  const Result r = run_job(second);
  CHECK(r.status == Status::budget_exhausted);
  CHECK(r.steps == 1000);
  // Sheared on in the same direction, it carries a positive stress.
  CHECK(r.observables.at("sigma").mean > 0.0);

  second.init.from_file = path + ".missing";
  const Result bad = run_job(second);
  CHECK(bad.status == Status::invalid);
  CHECK(bad.reason.find(".missing") != std::string::npos);
}
