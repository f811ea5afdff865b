// Checkpoint format versions (common/runner_checkpoint.h): version 3 adds the
// planned rule's end to the counters; a version-2 checkpoint, written here
// field by field as version 2 laid it out, is read with no end planned and
// resumes to the same bits as the version-3 checkpoint of the same state.
// Unknown versions are refused with the versions this binary reads.
#include <catch2/catch.hpp>

#include <cstdint>
#include <string>

#include "common/binary_io.h"
#include "common/runner_checkpoint.h"
#include "runner_fixture.h"

using namespace rheo;

namespace {

constexpr std::uint64_t kMagic = 0x314e5552'4f454852ull;  // "RHEORUN1"

// The version-2 layout: the counters without the plan, then the series and
// the two nested blobs.
Blob as_version(const JobSpec& job, const RunnerCheckpoint& c, std::uint32_t version) {
  BlobWriter w;
  w.put(kMagic);
  w.put(version);
  w.put_string(physics_identity(job));
  const RunnerCounters& k = c.counters;
  w.put(k.steps);
  w.put(k.dt);
  w.put(k.segment_step);
  w.put(k.segment_strain);
  w.put(k.sample_spacing);
  w.put(k.next_sample_step);
  w.put(k.samples_at_dt);
  w.put(k.dt_changes);
  w.put(k.next_analysis_sample);
  w.put(k.slide_energy_at_sample);
  w.put(k.time_at_sample);
  w.put(k.wall_s);
  c.series.save(w);
  w.put_vector(c.engine);
  w.put_vector(c.micro);
  return w.finish();
}

}  // namespace

TEST_CASE("a version-2 checkpoint is read with no planned end and resumes to the same bits", "[checkpoint]") {
  const JobSpec job = test::small_job();
  const Result whole = run_job(job);
  const Blob v3 = test::interrupted_at(job, 30);  // stopped at step 1500
  const RunnerCheckpoint c = decode_checkpoint(job, v3);
  REQUIRE(c.counters.plan_samples == 0);
  const Blob v2 = as_version(job, c, 2);
  const RunnerCheckpoint back = decode_checkpoint(job, v2);
  CHECK(back.counters.steps == c.counters.steps);
  CHECK(back.counters.plan_samples == 0);
  CHECK(back.counters.plan_rel_error == 0.0);
  CHECK(back.series.size() == c.series.size());
  CHECK(test::comparable(run_job(job, {}, &v2)) == test::comparable(whole));
  CHECK(test::comparable(run_job(job, {}, &v3)) == test::comparable(whole));

  for (const std::uint32_t version : {1u, 4u}) {
    try {
      decode_checkpoint(job, as_version(job, c, version));
      FAIL("version " << version << " accepted");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()) ==
            "checkpoint: version " + std::to_string(version) + " not supported (this binary reads 2 - 3)");
    }
  }
}

TEST_CASE("version 3 is written only with a planned end, and its plan fields must agree", "[checkpoint][stopping]") {
  JobSpec job = test::small_job();
  const Blob plain = test::interrupted_at(job, 30);
  BlobReader r(plain);
  r.get<std::uint64_t>();
  CHECK(r.get<std::uint32_t>() == 2u);  // no plan: the old format, which older binaries read

  RunnerCheckpoint c = decode_checkpoint(job, plain);
  c.counters.plan_samples = static_cast<std::int64_t>(c.series.size()) + 10;
  c.counters.plan_rel_error = 0.05;
  const Blob planned = encode_checkpoint(job, c);
  BlobReader r3(planned);
  r3.get<std::uint64_t>();
  CHECK(r3.get<std::uint32_t>() == 3u);
  const RunnerCheckpoint back = decode_checkpoint(job, planned);
  CHECK(back.counters.plan_samples == c.counters.plan_samples);
  CHECK(back.counters.plan_rel_error == 0.05);

  // A plan without its target, or a target without a plan, is refused.
  for (const auto& [samples, rel] : {std::pair<std::int64_t, double>{5, 0.0}, {0, 0.05}, {-1, 0.05}}) {
    c.counters.plan_samples = samples;
    c.counters.plan_rel_error = rel;
    CHECK_THROWS_WITH(decode_checkpoint(job, encode_checkpoint(job, c)), "checkpoint: inconsistent runner counters");
  }
}
