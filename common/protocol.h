#pragma once
// The worker <-> scheduler protocol: command names and heartbeat policy, in
// one place (ZeroMQ guide, Majordomo and Paranoid Pirate patterns).
// docs/protocol.md describes the conversation; schemas/messages.schema.json
// the JSON bodies; common/messages.h the C++ structs.
//
// Frames, worker DEALER -> scheduler ROUTER (the ROUTER prepends the identity):
//   [identity] [""] [command] [json body] [optional binary blob]
// The blob (a checkpoint) travels as its own frame, never base64 in JSON.

#include <chrono>
#include <cstddef>
#include <cstdint>

namespace rheo::protocol {

// Protocol version a worker states in its hello; the broker refuses others.
inline constexpr int kVersion = 1;

// Worker -> scheduler.
inline constexpr const char* kHello = "hello";            // who I am
inline constexpr const char* kReady = "ready";            // give me a job
inline constexpr const char* kHeartbeat = "heartbeat";    // alive (+ job progress)
inline constexpr const char* kCheckpoint = "checkpoint";  // + blob frame
inline constexpr const char* kResult = "result";          // job finished
inline constexpr const char* kFailed = "failed";          // job could not run
inline constexpr const char* kReleased = "released";      // hand the job back (SIGTERM)
// Scheduler -> worker.
inline constexpr const char* kJob = "job";          // + blob frame when resuming
inline constexpr const char* kCancel = "cancel";    // stop this job, discard it
inline constexpr const char* kThreads = "threads";  // run this job on N engine threads from now on
inline constexpr const char* kAck = "ack";          // stored / committed
inline constexpr const char* kNack = "nack";        // refused (stale attempt, invalid)
// Both ways: kHeartbeat (the scheduler beats idle and busy workers alike).

// Paranoid Pirate heartbeat policy: a peer silent for kLiveness intervals is
// dead. The worker then reconnects with a fresh socket after a backoff that
// starts at kReconnectInitial and doubles up to kReconnectMax.
inline constexpr int kLiveness = 3;
inline constexpr std::chrono::milliseconds kHeartbeatInterval{1000};
inline constexpr std::chrono::milliseconds kReconnectInitial{1000};
inline constexpr std::chrono::milliseconds kReconnectMax{32000};

// A worker that has sent a result, checkpoint or release and heard no ack in
// this long sends it again (the scheduler acks duplicates idempotently).
inline constexpr std::chrono::milliseconds kResendInterval{2000};

// Lease: a job handed out belongs to its worker until this long after the
// last heartbeat. Long against the heartbeat interval so a busy machine does
// not lose jobs; `serve --lease S` overrides.
inline constexpr double kDefaultLeaseSeconds = 30.0;

// Size bounds. ZMQ_MAXMSGSIZE on the ROUTER drops a peer that sends a larger
// frame; the JSON body has its own, tighter bound checked before parsing.
// A checkpoint of N = 10^5 disks with contact springs is a few tens of MB.
inline constexpr std::int64_t kMaxFrameBytes = 256ll << 20;
inline constexpr std::size_t kMaxJsonBytes = 8u << 20;
inline constexpr std::size_t kMaxFrames = 5;  // identity, "", command, json, blob
// A configuration in a body (a result's final_state, a job's
// warm_start.configuration: extended XYZ text, about 220 bytes a particle,
// so N up to about 19000) leaves room for the rest of the body.
inline constexpr std::size_t kMaxConfigurationBytes = kMaxJsonBytes / 2;

}  // namespace rheo::protocol
