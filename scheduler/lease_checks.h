#pragma once
// Checks of what a lease holder sends, against the lease as handed out
// (docs/protocol.md, "What the scheduler checks"). Each returns "" when the
// message is acceptable, else a one-line reason for the nack. No I/O, no
// store: the broker passes the leased spec (Store::lease_binding).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/blob.h"
#include "common/job_spec.h"

namespace rheo {

// A checkpoint blob (docs/protocol.md, "Checkpoint blob"): trailing checksum,
// magic, format version, the job identity it was written for (it must be
// the leased job's), and counters that agree with each other. The runner's
// own decoder does the reading (common/runner_checkpoint.h), so what is
// accepted here is exactly what a worker can resume.
std::string checkpoint_problem(const JobSpec& leased, const Blob& blob);

// A result (already valid against schemas/result.schema.json): its echoed
// job must be the leased spec (both canonicalised: parsed and written back
// with defaults filled in), `target_met` must be true when the status is
// converged, false when it is budget_exhausted, unstable or invalid (either
// for planned_length, whose final estimate decides), and its strain must be within the budget (run.strain_max,
// plus one step of strain: the runner stops at the first step past it) for
// a job prepared from scratch (one started from init.from_file, or
// warm_started from a configuration, counts its strain from the
// configuration's).
std::string result_problem(const nlohmann::json& result, const nlohmann::json& leased_spec,
                           bool warm_started = false);

// A result's final state (extended XYZ text): its first line must be the
// leased job's particle count. The scheduler reads no further: the worker
// that starts a job from it checks the rest.
std::string final_state_problem(const std::string& xyz, const nlohmann::json& leased_spec);

}  // namespace rheo
