#include "scheduler/warm_start_dispatch.h"

#include <stdexcept>

#include "common/job_json.h"
#include "scheduler/warm_start.h"

namespace rheo::warm_start {

bool held_back(const Store& /*store*/, const QueuedJob& q) {
  if (!q.warm_start || q.has_checkpoint || q.has_warm_start) return false;
  const auto init = q.spec.find("init");
  if (init != q.spec.end() && init->is_object()) {
    const auto file = init->find("from_file");
    if (file != init->end() && file->is_string() && !file->get<std::string>().empty()) return false;
  }
  // waits_for_source, asked of the store in the queue read: the nearest
  // queued or running job of its chain at a higher rate.
  return !q.unfinished_above.empty();
}

namespace {

// The recorded start of a job, as it goes out.
Start recorded(const WarmStartRecord& r, nlohmann::json spec) {
  Start s{std::move(spec), r.source_id, r.xyz};
  if (!r.xyz) s.spec["init"]["from_file"] = r.legacy_path;  // an older scheduler's start file
  return s;
}

}  // namespace

Start start_for(Store& store, const Lease& lease, nlohmann::json spec) {
  JobSpec job;
  try {
    job = job_from_json(spec);
  } catch (const JobError&) {
    return {std::move(spec), {}, {}};  // the broker refuses it on its own terms
  }
  if (!job.init.from_file.empty()) return {std::move(spec), {}, {}};  // the user chose the start

  if (const auto r = store.warm_start_of(lease.job_id)) return recorded(*r, std::move(spec));
  // Started cold earlier (stay cold), or no sweep of it asks for warm starts.
  if (lease.checkpoint || !lease.warm_start) return {std::move(spec), {}, {}};

  ResultFilter filter;
  filter.phi = job.phi;
  filter.state = JobState::done;
  std::vector<StoredJob> done;
  for (const ResultRow& row : store.results(filter)) {
    try {
      const nlohmann::json r = nlohmann::json::parse(row.result_json);
      StoredJob s;
      s.job_id = row.job_id;
      s.job = job_from_json(r.at("job"));
      s.finished = true;
      s.status = status_from_string(r.at("status").get<std::string>());
      s.has_final_state = store.has_final_state(row.job_id);
      done.push_back(std::move(s));
    } catch (const std::exception&) {
      continue;  // a stored result the policy cannot read is no source
    }
  }
  const auto src = pick_source(job, done);
  if (!src) return {std::move(spec), {}, {}};
  const std::string& source = done[*src].job_id;
  if (const Verdict v = store.record_warm_start(lease.job_id, lease.attempt, source); !v) {
    store.log_event(lease.job_id, "warm-start-skipped", "cold start: " + v.reason);
    return {std::move(spec), {}, {}};
  }
  const auto r = store.warm_start_of(lease.job_id);
  if (!r) throw StoreError("warm start of job " + lease.job_id + " recorded but not found");
  return recorded(*r, std::move(spec));
}

}  // namespace rheo::warm_start
