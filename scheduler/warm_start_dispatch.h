#pragma once
// Warm start at dispatch time: the store-facing half of scheduler/warm_start.h.
// The broker calls warm_start_spec() for every lease of a sweep that asked
// for warm starts, with the spec it is about to send; the answer is the spec
// to send instead.
//  - A fresh lease (no checkpoint of its own) gets init.from_file pointing at
//    the final state of the chain's nearest higher-rate finished job
//    (pick_source), written as XYZ under `state_dir`; the choice is recorded
//    as a "warm-start" event on the job.
//  - A re-lease of a job that was warm-started (worker lost, lease expired)
//    gets the same init.from_file again, so its checkpoint (whose identity
//    includes init) stays valid and the result stays bit-identical.
//  - A job whose spec already names an init.from_file, or with no source,
//    goes out unchanged (cold start).
// The job's identity is computed at submit time from the spec as submitted,
// so warm starting never changes it.

#include <string>

#include <nlohmann/json.hpp>

#include "scheduler/store.h"

namespace rheo::warm_start {

inline constexpr const char* kWarmStartEvent = "warm-start";

// Never throws for a missing or unusable source: the job then starts cold
// (and the reason is logged as the event text).
nlohmann::json warm_start_spec(Store& store, const Lease& lease, nlohmann::json spec, const std::string& state_dir);

}  // namespace rheo::warm_start
