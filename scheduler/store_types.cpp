#include "scheduler/store_types.h"

#include "scheduler/store_error.h"

namespace rheo {

const char* to_string(JobState s) {
  switch (s) {
    case JobState::queued: return "queued";
    case JobState::running: return "running";
    case JobState::done: return "done";
    case JobState::failed: return "failed";
    case JobState::cancelled: return "cancelled";
  }
  return "?";
}

JobState job_state_from_string(const std::string& s) {
  for (JobState st : kAllJobStates)
    if (s == to_string(st)) return st;
  throw StoreError("state: must be one of queued, running, done, failed, cancelled (got \"" + s + "\")");
}

}  // namespace rheo
