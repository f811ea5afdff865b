#pragma once
// Protocol messages as plain structs, their JSON bodies, and validation
// (schemas/messages.schema.json describes the same bodies; a test checks that
// the two agree). No sockets here: a message is a command, a JSON body and an
// optional binary blob (common/protocol.h gives the frame layout).
//
// Decoding never trusts its input: a body that does not parse, has a wrong
// type, an unknown key or a value out of range throws MessageError with a
// one-line reason naming the field, e.g.
//   "heartbeat.attempt: must be an integer in [1, 1000000] (got 0)"

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/blob.h"
#include "common/job_spec.h"
#include "common/progress.h"

namespace rheo::msg {

struct MessageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Which attempt of which job a message is about. The attempt is the lease
// epoch: it grows every time the job is handed out, so a message from an
// older lease can be recognised and refused.
//
// `token` is the lease token (docs/protocol.md, "Who may act on a lease"):
// 32 lowercase hex digits, random, handed out with the job. A worker echoes
// it as `lease_token` in every message about the job; it lets a worker that
// reconnected (new routing identity) prove the lease is its own. It never
// travels from the scheduler except inside `job`.
struct JobRef {
  std::string job_id;
  std::int64_t attempt = 0;
  std::string token;
};

struct Hello {
  std::string worker_id;  // stable for the worker process's life, survives reconnects
  int version = 0;        // protocol::kVersion
  int cores = 1;
  std::string host;
};

struct Ready {};

// Sent both ways. From a worker with a job it carries the job and progress
// (and renews the lease); from an idle worker or the scheduler it is empty.
struct Heartbeat {
  std::optional<JobRef> job;
  std::optional<Progress> progress;
};

// A warm start as the job message carries it (docs/protocol.md): the job it
// comes from and that job's final configuration, extended XYZ text
// (worker/io/xyz.h). The worker reads it; the scheduler only passes it on.
struct WarmStart {
  std::string source;         // the source's job id
  std::string configuration;  // extended XYZ, not empty
};

// Scheduler -> worker: run this. When has_checkpoint, the blob frame holds
// the checkpoint to resume from; otherwise warm_start, when set, is the
// configuration to start from instead of a random preparation.
struct Job {
  JobRef ref;  // ref.token: the lease token, required in a job
  JobSpec spec;
  bool has_checkpoint = false;
  double lease_s = 0.0;
  std::string note;  // why the spec differs from the stored one (e.g. "retry with dt halved")
  std::optional<WarmStart> warm_start;
};

// Worker -> scheduler; the blob frame holds the checkpoint.
struct Checkpoint {
  JobRef ref;
  Progress progress;
};

struct ResultMsg {
  JobRef ref;
  nlohmann::json result;  // schemas/result.schema.json; checked by result_from_json
  // The job's final configuration (extended XYZ text) when it ended in a
  // steady state: what a warm start of its chain starts from. "" for none.
  std::string final_state;
};

struct Failed {
  JobRef ref;
  std::string reason;
};

// Worker -> scheduler: I stop working on this job (SIGTERM); its latest
// checkpoint was sent (and acked) before.
struct Released {
  JobRef ref;
};

struct Cancel {
  JobRef ref;
  std::string reason;
};

// Scheduler -> worker: run this job on `threads` engine threads from the
// next step on (docs/protocol.md, "Threads at the tail of a sweep"). The
// thread count is an execution setting: the job's bits do not change.
struct Threads {
  JobRef ref;
  int threads = 1;
};

// Acknowledgement (stored / committed) or refusal of one worker message.
struct Ack {
  JobRef ref;
  std::string of;  // the command acknowledged: checkpoint, result, failed, released
};

// A refusal. `of` is the worker command refused (any of them); `ref` is
// empty (job_id "") when the refused message was not about a job (hello,
// ready, or a body too broken to name one). `versions` is set only in the
// answer to a hello with an unsupported protocol version: the versions this
// scheduler speaks.
struct Nack {
  JobRef ref;
  std::string of;
  std::string reason;
  std::vector<int> versions;
};

// One message as it travels: command frame, JSON body frame, optional blob.
struct Envelope {
  std::string command;
  std::string body;  // JSON text
  std::optional<Blob> blob;
};

// Encoding: struct -> envelope (body dumped compactly).
Envelope encode(const Hello& m);
Envelope encode(const Ready& m);
Envelope encode(const Heartbeat& m);
Envelope encode(const Job& m, const Blob* checkpoint = nullptr);
Envelope encode(const Checkpoint& m, const Blob& blob);
Envelope encode(const ResultMsg& m);
Envelope encode(const Failed& m);
Envelope encode(const Released& m);
Envelope encode(const Cancel& m);
Envelope encode(const Threads& m);
Envelope encode(const Ack& m);
Envelope encode(const Nack& m);

// Bodies as JSON (what the schema describes).
nlohmann::json to_json(const Hello& m);
nlohmann::json to_json(const Heartbeat& m);
nlohmann::json to_json(const Job& m);
nlohmann::json to_json(const Checkpoint& m);
nlohmann::json to_json(const ResultMsg& m);
nlohmann::json to_json(const Failed& m);
nlohmann::json to_json(const Released& m);
nlohmann::json to_json(const Cancel& m);
nlohmann::json to_json(const Threads& m);
nlohmann::json to_json(const Ack& m);
nlohmann::json to_json(const Nack& m);

// Decoding: each throws MessageError with a one-line reason.
Hello decode_hello(const nlohmann::json& body);
Ready decode_ready(const nlohmann::json& body);
Heartbeat decode_heartbeat(const nlohmann::json& body);
Job decode_job(const nlohmann::json& body);
Checkpoint decode_checkpoint(const nlohmann::json& body);
ResultMsg decode_result(const nlohmann::json& body);
Failed decode_failed(const nlohmann::json& body);
Released decode_released(const nlohmann::json& body);
Cancel decode_cancel(const nlohmann::json& body);
Threads decode_threads(const nlohmann::json& body);
Ack decode_ack(const nlohmann::json& body);
Nack decode_nack(const nlohmann::json& body);

// Parses the body text of an envelope, bounded by protocol::kMaxJsonBytes,
// and checks that the blob frame is present exactly when the command carries
// one (checkpoint always, job when has_checkpoint). Throws MessageError.
nlohmann::json parse_body(const Envelope& e);

// Validates a whole envelope by command (decodes and discards); throws
// MessageError, including for an unknown command. Used by tests and by the
// schema agreement check.
void validate(const Envelope& e);

Progress progress_from_json(const nlohmann::json& j, const std::string& path);

// The job a worker message is about, read leniently from a body that failed
// to decode (so that the refusal can name it): job_id and attempt when both
// are present and well-formed, and lease_token when well-formed. None when
// the body does not name a job.
std::optional<JobRef> job_ref_of(const nlohmann::json& body);

// Whether `command` is one a worker sends (hello ... released).
bool is_worker_command(const std::string& command);

// A fresh lease token: 32 lowercase hex digits from the kernel's random
// source (getrandom), 128 bits.
std::string new_lease_token();
nlohmann::json to_json(const Progress& p);

}  // namespace rheo::msg
