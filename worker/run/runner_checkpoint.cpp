#include "worker/run/runner_checkpoint.h"

#include <stdexcept>

#include "common/binary_io.h"
#include "common/job_json.h"

namespace rheo {

namespace {
constexpr std::uint64_t kMagic = 0x314e5552'4f454852ull;  // "RHEORUN1"
constexpr std::uint32_t kVersion = 1;
}  // namespace

std::string physics_identity(const JobSpec& job) {
  nlohmann::json j = job_to_json(job);
  // The sampling interval stays: a series with two spacings would break the
  // blocking estimate. Budgets, targets and groups may change.
  const double sample_strain = j["run"]["sample_strain"];
  j.erase("run");
  j.erase("observables");
  j["run"] = {{"sample_strain", sample_strain}};
  return j.dump();
}

Blob encode_checkpoint(const JobSpec& job, const RunnerCheckpoint& c) {
  BlobWriter w;
  w.put(kMagic);
  w.put(kVersion);
  w.put_string(physics_identity(job));
  w.put(c.counters.steps);
  w.put(c.counters.slide_energy_at_sample);
  w.put(c.counters.next_analysis_step);
  w.put(c.counters.wall_s);
  c.series.save(w);
  w.put_vector(c.engine);
  w.put_vector(c.micro);
  return w.finish();
}

RunnerCheckpoint decode_checkpoint(const JobSpec& job, const Blob& blob) {
  BlobReader r(blob);  // verifies the checksum
  if (r.get<std::uint64_t>() != kMagic) throw std::runtime_error("checkpoint: not a rheosweep runner checkpoint");
  const auto version = r.get<std::uint32_t>();
  if (version != kVersion)
    throw std::runtime_error("checkpoint: version " + std::to_string(version) + " not supported (this binary reads " +
                             std::to_string(kVersion) + ")");
  if (r.get_string() != physics_identity(job))
    throw std::runtime_error(
        "checkpoint: belongs to another job (phi, rate, n, seed, model, numerics, init or run.sample_strain differ)");
  RunnerCheckpoint c;
  c.counters.steps = r.get<std::int64_t>();
  c.counters.slide_energy_at_sample = r.get<double>();
  c.counters.next_analysis_step = r.get<std::int64_t>();
  c.counters.wall_s = r.get<double>();
  c.series.load(r);
  c.engine = r.get_vector<std::uint8_t>();
  c.micro = r.get_vector<std::uint8_t>();
  if (!r.at_end()) throw std::runtime_error("checkpoint: trailing bytes");
  return c;
}

}  // namespace rheo
