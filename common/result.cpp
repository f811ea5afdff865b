#include "common/result.h"

#include <unistd.h>

#include <stdexcept>

#include "build_info.h"
#include "git_commit.h"

namespace rheo {

const char* to_string(Status s) {
  switch (s) {
    case Status::converged: return "converged";
    case Status::planned_length: return "planned_length";
    case Status::budget_exhausted: return "budget_exhausted";
    case Status::unstable: return "unstable";
    case Status::invalid: return "invalid";
  }
  return "invalid";
}

Status status_from_string(const std::string& s) {
  if (s == "converged") return Status::converged;
  if (s == "planned_length") return Status::planned_length;
  if (s == "budget_exhausted") return Status::budget_exhausted;
  if (s == "unstable") return Status::unstable;
  if (s == "invalid") return Status::invalid;
  throw std::invalid_argument("status: must be one of converged, planned_length, budget_exhausted, unstable, invalid (got '" + s + "')");
}

std::string status_problem(Status status, bool target_met, RunParams::Stopping stopping) {
  if (status == Status::planned_length)
    return stopping == RunParams::Stopping::planned
               ? ""
               : "result.status: planned_length belongs to a job with run.stopping \"planned\"";
  if (target_met != (status == Status::converged))
    return std::string("result.target_met: ") + (target_met ? "true" : "false") + " contradicts status " +
           to_string(status) + " (true when converged, either when planned_length, false otherwise)";
  return "";
}

Provenance current_provenance() {
  Provenance p;
  p.version = build::kVersion;
  p.git_commit = build::kGitCommit;
  p.compiler = build::kCompiler;
  p.flags = build::kFlags;
  p.build_type = build::kBuildType;
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) == 0) p.host = host;
  return p;
}

}  // namespace rheo
