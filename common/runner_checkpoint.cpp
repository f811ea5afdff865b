#include "common/runner_checkpoint.h"

#include <stdexcept>

#include "common/binary_io.h"
#include "common/job_json.h"

namespace rheo {

namespace {
constexpr std::uint64_t kMagic = 0x314e5552'4f454852ull;  // "RHEORUN1"
// Version 3 only for a checkpoint that holds a planned end, so that every
// other checkpoint stays readable by binaries that read version 2 only.
constexpr std::uint32_t kVersion = 3;
constexpr std::uint32_t kOldestReadable = 2;  // version 2: no planned end

using nlohmann::json;

// The first field (as a dotted path) where two identities differ, with both
// values: what the refusal names.
std::string first_difference(const json& saved, const json& job, const std::string& path) {
  if (saved.is_object() && job.is_object()) {
    for (auto it = saved.begin(); it != saved.end(); ++it) {
      const std::string p = path.empty() ? it.key() : path + "." + it.key();
      const auto jt = job.find(it.key());
      if (jt == job.end()) return p + " (only in the checkpoint)";
      const std::string d = first_difference(*it, *jt, p);
      if (!d.empty()) return d;
    }
    for (auto jt = job.begin(); jt != job.end(); ++jt)
      if (!saved.contains(jt.key())) return (path.empty() ? jt.key() : path + "." + jt.key()) + " (only in the job)";
    return "";
  }
  if (saved == job) return "";
  return path + ": checkpoint " + saved.dump() + ", job " + job.dump();
}

}  // namespace

std::string physics_identity(const JobSpec& job) {
  json j = job_to_json(job);
  // The sampling interval stays: a series with two spacings would break the
  // blocking estimate. Budgets, targets and groups may change, and so may dt
  // (runner_checkpoint.h, the dt rule).
  const double sample_strain = j["run"]["sample_strain"];
  j.erase("run");
  j.erase("observables");
  j["run"] = {{"sample_strain", sample_strain}};
  j["numerics"].erase("dt");
  return j.dump();
}

Blob encode_checkpoint(const JobSpec& job, const RunnerCheckpoint& c) {
  BlobWriter w;
  const bool plan = c.counters.plan_samples > 0 || c.counters.plan_rel_error != 0.0;
  w.put(kMagic);
  w.put(plan ? kVersion : kOldestReadable);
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
  if (plan) {
    w.put(k.plan_samples);
    w.put(k.plan_rel_error);
  }
  c.series.save(w);
  w.put_vector(c.engine);
  w.put_vector(c.micro);
  return w.finish();
}

RunnerCheckpoint decode_checkpoint(const JobSpec& job, const Blob& blob) {
  BlobReader r(blob);  // verifies the checksum
  if (r.get<std::uint64_t>() != kMagic) throw std::runtime_error("checkpoint: not a rheosweep runner checkpoint");
  const auto version = r.get<std::uint32_t>();
  if (version < kOldestReadable || version > kVersion)
    throw std::runtime_error("checkpoint: version " + std::to_string(version) + " not supported (this binary reads " +
                             std::to_string(kOldestReadable) + " - " + std::to_string(kVersion) + ")");
  const std::string saved = r.get_string();
  const std::string mine = physics_identity(job);
  if (saved != mine) {
    const json a = json::parse(saved, nullptr, /*allow_exceptions=*/false);
    const std::string d = a.is_discarded() ? "unreadable identity" : first_difference(a, json::parse(mine), "");
    throw std::runtime_error("checkpoint: belongs to another job (" + d +
                             "; only numerics.dt, run other than sample_strain, and observables may differ)");
  }
  RunnerCheckpoint c;
  RunnerCounters& k = c.counters;
  k.steps = r.get<std::int64_t>();
  k.dt = r.get<double>();
  k.segment_step = r.get<std::int64_t>();
  k.segment_strain = r.get<double>();
  k.sample_spacing = r.get<double>();
  k.next_sample_step = r.get<std::int64_t>();
  k.samples_at_dt = r.get<std::int64_t>();
  k.dt_changes = r.get<std::int64_t>();
  k.next_analysis_sample = r.get<std::int64_t>();
  k.slide_energy_at_sample = r.get<double>();
  k.time_at_sample = r.get<double>();
  k.wall_s = r.get<double>();
  if (version >= 3) {
    k.plan_samples = r.get<std::int64_t>();
    k.plan_rel_error = r.get<double>();
  }
  if (k.plan_samples < 0 || !(k.plan_rel_error >= 0.0) || (k.plan_samples > 0) != (k.plan_rel_error > 0.0) ||
      !(k.dt > 0.0) || !(k.sample_spacing > 0.0) || k.segment_step < 0 || k.segment_step > k.steps ||
      k.next_sample_step <= k.steps || k.samples_at_dt < 0 || k.dt_changes < 0 || k.next_analysis_sample < 0)
    throw std::runtime_error("checkpoint: inconsistent runner counters");
  c.series.load(r);
  if (static_cast<std::size_t>(k.samples_at_dt) > c.series.size())
    throw std::runtime_error("checkpoint: inconsistent runner counters");
  c.engine = r.get_vector<std::uint8_t>();
  c.micro = r.get_vector<std::uint8_t>();
  if (!r.at_end()) throw std::runtime_error("checkpoint: trailing bytes");
  return c;
}

}  // namespace rheo
