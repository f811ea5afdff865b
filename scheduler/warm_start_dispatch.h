#pragma once
// Warm start at dispatch time: the store-facing half of scheduler/warm_start.h.
// Warm start is a property of the sweep (sweeps.warm_start, set by `submit
// --warm-start` or `run --warm-start`), so whichever command runs the broker
// (`serve`, `run`) applies it the same way:
//  - held_back() is the broker's hold-back test for Store::lease_next: a
//    queued job of a warm-start sweep waits while a higher-rate job of its
//    chain is queued or running (waits_for_source). The top of every chain
//    never waits, so while anything is queued something can be leased.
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

// Whether lease_next should pass over `job` for now. Only jobs of warm-start
// sweeps wait, and only before their start is fixed: a job that names its own
// init.from_file, has a checkpoint of its own (it ran before, cold or warm) or
// has a recorded warm start never waits. A spec that does not parse never
// waits either (the broker refuses it on its own terms).
bool held_back(const Store& store, const QueuedJob& job);

// Where the hand-over XYZ files go when the broker is not told: DB.warm/ next
// to the store file, as an absolute path, because the path travels to the
// workers in init.from_file (workers on other hosts need it on a shared
// filesystem).
std::string default_state_dir(const std::string& db_path);

// Never throws for a missing or unusable source: the job then starts cold
// (and the reason is logged as the event text).
nlohmann::json warm_start_spec(Store& store, const Lease& lease, nlohmann::json spec, const std::string& state_dir);

}  // namespace rheo::warm_start
