#pragma once
// JSON <-> JobSpec, with validation. A bad job is rejected with a one-line
// reason that names the field (dotted path) and its allowed range, e.g.
//   "job.phi: must be in (0, 1) (got 1.2)"
// The C++ validator and schemas/job.schema.json must agree; a test checks
// both on tests/data/jobs/{good,bad}/*.json.

#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/job_spec.h"

namespace rheo {

struct JobError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Parses and validates; unknown keys, wrong types and out-of-range values
// throw JobError. Missing keys take their defaults.
JobSpec job_from_json(const nlohmann::json& j);

// The full job, every default filled in, keys in a fixed order of nesting
// (nlohmann::json sorts object keys): this is the canonical form.
nlohmann::json job_to_json(const JobSpec& job);

// Applies "--set key=value" overrides with dotted keys (run.strain_max=3,
// observables=flow,contacts). The value is read as JSON when it parses as
// JSON, else as a string; for `observables` a comma list is accepted.
// Throws JobError on a malformed assignment. Validation happens afterwards,
// in job_from_json.
void apply_overrides(nlohmann::json& job, const std::vector<std::string>& assignments);

// Reads a job file; throws JobError with the path on I/O or parse errors.
nlohmann::json read_json_file(const std::string& path);

// A job file with "--set" overrides applied, validated: read_json_file,
// apply_overrides, job_from_json. Throws JobError.
JobSpec load_job_file(const std::string& path, const std::vector<std::string>& sets);

}  // namespace rheo
