#include "scheduler/warm_start_dispatch.h"

#include <filesystem>
#include <stdexcept>

#include "common/job_json.h"
#include "scheduler/warm_start.h"
#include "scheduler/warm_start_state.h"

namespace rheo::warm_start {

namespace {

constexpr const char* kFromPrefix = "from ";
constexpr const char* kViaPrefix = " via ";

// The recorded choice: "from SOURCE_ID via PATH".
std::string recorded_path(const Store& store, const std::string& job_id) {
  const auto events = store.job_events(job_id, kWarmStartEvent);
  for (auto it = events.rbegin(); it != events.rend(); ++it) {
    const auto at = it->text.rfind(kViaPrefix);
    if (it->text.rfind(kFromPrefix, 0) == 0 && at != std::string::npos) return it->text.substr(at + 5);
  }
  return {};
}

}  // namespace

bool held_back(const Store& store, const QueuedJob& q) {
  if (!q.warm_start || q.has_checkpoint) return false;
  JobSpec job;
  try {
    job = job_from_json(q.spec);
  } catch (const JobError&) {
    return false;
  }
  if (!job.init.from_file.empty() || !recorded_path(store, q.job_id).empty()) return false;
  std::vector<StoredJob> chain;
  for (const PhiJob& p : store.jobs_above(job.phi, job.rate)) {
    StoredJob s;
    s.job_id = p.job_id;
    try {
      s.job = job_from_json(p.spec);
    } catch (const JobError&) {
      continue;  // never dispatched either: nothing to wait for
    }
    s.finished = p.state != JobState::queued && p.state != JobState::running;
    chain.push_back(std::move(s));
  }
  return waits_for_source(job, chain);
}

std::string default_state_dir(const std::string& db_path) {
  return std::filesystem::absolute(db_path + ".warm").lexically_normal().string();
}

nlohmann::json warm_start_spec(Store& store, const Lease& lease, nlohmann::json spec, const std::string& state_dir) {
  JobSpec job;
  try {
    job = job_from_json(spec);
  } catch (const JobError&) {
    return spec;  // the broker refuses it on its own terms
  }
  if (!job.init.from_file.empty()) return spec;  // the user chose the start

  if (const std::string path = recorded_path(store, lease.job_id); !path.empty()) {
    spec["init"]["from_file"] = path;  // same start as the first attempt
    return spec;
  }
  if (lease.checkpoint) return spec;  // started cold earlier: stay cold

  ResultFilter filter;
  filter.phi = job.phi;
  filter.state = JobState::done;
  std::vector<StoredJob> done;
  for (const ResultRow& row : store.results(filter)) {
    const auto text = store.result_json(row.job_id);
    if (!text) continue;
    try {
      const nlohmann::json r = nlohmann::json::parse(*text);
      StoredJob s;
      s.job_id = row.job_id;
      s.job = job_from_json(r.at("job"));
      s.finished = true;
      s.status = status_from_string(r.at("status").get<std::string>());
      s.has_final_state = store.checkpoint(row.job_id).has_value();
      done.push_back(std::move(s));
    } catch (const std::exception&) {
      continue;  // a stored result the policy cannot read is no source
    }
  }
  const auto src = pick_source(job, done);
  if (!src) return spec;
  const StoredJob& source = done[*src];
  try {
    const auto cp = store.checkpoint(source.job_id);
    const Configuration c = final_configuration(source.job, cp->blob);
    std::filesystem::create_directories(state_dir);
    const std::string path = (std::filesystem::path(state_dir) / (lease.job_id + ".xyz")).string();
    write_initial_state(path, c);
    store.log_event(lease.job_id, kWarmStartEvent,
                    std::string(kFromPrefix) + source.job_id + kViaPrefix + path);
    spec["init"]["from_file"] = path;
  } catch (const std::exception& e) {
    store.log_event(lease.job_id, "warm-start-skipped", std::string("cold start: ") + e.what());
  }
  return spec;
}

}  // namespace rheo::warm_start
