#pragma once
// Warm start at dispatch time: the store-facing half of scheduler/warm_start.h.
// Warm start is a property of the sweep (sweeps.warm_start, set by `submit
// --warm-start` or `run --warm-start`), so whichever command runs the broker
// (`serve`, `run`) applies it the same way:
//  - held_back() is the broker's hold-back test for Store::lease_next: a
//    queued job of a warm-start sweep waits while a higher-rate job of its
//    chain is queued or running (waits_for_source). The top of every chain
//    never waits, so while anything is queued something can be leased.
// The broker calls start_for() for every lease, with the spec it is about to
// send; only jobs of sweeps that ask for warm starts get a new one, and a job
// keeps a start it had (also after its sweeps stopped asking). The start
// travels as data:
// the source's final state is the XYZ text its worker sent with the result
// (Store::final_state), copied on the job at its first lease
// (Store::record_warm_start) and sent in the job message's `warm_start`
// (docs/protocol.md), so workers on any host, with no shared filesystem,
// start from it. The scheduler never reads a configuration.
//  - A fresh lease (no checkpoint of its own) starts from the final state of
//    the chain's nearest higher-rate finished job (pick_source).
//  - A re-lease of a warm-started job (worker lost, lease expired) gets the
//    same start, so the result stays bit-identical; one with a checkpoint of
//    its own resumes from that (the broker then sends no configuration).
//  - A job whose spec already names an init.from_file, or with no source,
//    goes out cold.
//  - A start chosen by an older scheduler (an XYZ file under DB.warm/, the
//    migration's warm_starts.legacy_path) goes on with that file in
//    init.from_file, as it began.
// The job's identity is computed at submit time from the spec as submitted,
// so warm starting never changes it.

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "scheduler/store.h"

namespace rheo::warm_start {

// Whether lease_next should pass over `job` for now. Only jobs of warm-start
// sweeps wait, and only before their start is fixed: a job that names its own
// init.from_file, has a checkpoint of its own (it ran before, cold or warm) or
// has a recorded warm start never waits. The others wait while a job of their
// chain at a higher rate is queued or running (waits_for_source), which the
// store reads with the queue, in the same query (QueuedJob::unfinished_above):
// the test itself queries nothing, and runs outside the write transaction.
bool held_back(const Store& store, const QueuedJob& job);

// What a lease of a warm-start sweep goes out with.
struct Start {
  nlohmann::json spec;         // the spec to send (init.from_file set only for an older scheduler's start)
  std::string source_id;       // "" for a cold start
  std::optional<std::string> configuration;  // the XYZ text for the job's warm_start; unset: none to send
};

// Never throws for a missing or unusable source: the job then starts cold
// (and the reason is logged as a "warm-start-skipped" event).
Start start_for(Store& store, const Lease& lease, nlohmann::json spec);

}  // namespace rheo::warm_start
