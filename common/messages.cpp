#include "common/messages.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <limits>
#include <set>

#include <sys/random.h>

#include "common/job_json.h"
#include "common/json_fields.h"
#include "common/protocol.h"
#include "common/result_json.h"

namespace rheo::msg {

using nlohmann::json;

namespace {

// Bounds that keep garbage out of the store and the logs.
constexpr std::int64_t kMaxAttempt = 1000000;
constexpr std::size_t kMaxIdChars = 128;
constexpr std::int64_t kMaxThreads = 1024;  // as engine::Simulation::kMaxThreads
constexpr std::size_t kMaxReasonChars = 4096;
const std::set<std::string> kAckable = {"checkpoint", "result", "failed", "released", "heartbeat"};
const std::set<std::string> kWorkerCommands = {"hello",  "ready",  "heartbeat", "checkpoint",
                                               "result", "failed", "released"};
constexpr std::size_t kTokenChars = 32;

using Fields = JsonFields<MessageError>;

[[noreturn]] void fail(const std::string& path, const std::string& what, const json& got) {
  Fields::fail(path, what, got);
}

enum class Token { forbidden, optional, required };

bool is_token(const std::string& s) {
  if (s.size() != kTokenChars) return false;
  for (const char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

JobRef take_ref(Fields& f, Token token) {
  JobRef r;
  r.job_id = f.printable("job_id", true, kMaxIdChars, true);
  r.attempt = f.integer("attempt", true, 1, kMaxAttempt);
  if (token != Token::forbidden) {
    r.token = f.text("lease_token", token == Token::required, kTokenChars);
    if (f.take("lease_token", false) && !is_token(r.token))
      throw MessageError(f.sub("lease_token") + ": must be 32 lowercase hex digits");
  }
  return r;
}

// The token goes only where the protocol carries it (job, and the worker's
// messages about a job), never into ack, nack or cancel.
void put_ref(json& j, const JobRef& r, bool with_token) {
  j["job_id"] = r.job_id;
  j["attempt"] = r.attempt;
  if (with_token && !r.token.empty()) j["lease_token"] = r.token;
}

// Invalid UTF-8 (a reason that quotes a peer's bytes, cut mid-character) is
// replaced rather than thrown on: an answer must always be encodable.
Envelope envelope(const char* command, const json& body) {
  return Envelope{command, body.dump(-1, ' ', false, json::error_handler_t::replace), std::nullopt};
}

// Deepest nesting of arrays and objects in JSON text, strings skipped. The
// parser, dump() and the destructor of nlohmann::json recurse per level, so
// a hostile "[[[[..." of a few megabytes would overflow the stack: the depth
// is checked on the raw text before anything is parsed.
std::size_t nesting_depth(const std::string& text) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') deepest = std::max(deepest, ++depth);
    else if ((c == ']' || c == '}') && depth > 0) --depth;
  }
  return deepest;
}
constexpr std::size_t kMaxNesting = 64;  // a result (functions inside observables) needs about 5

}  // namespace

json to_json(const Progress& p) {
  json j = {{"phase", to_string(p.phase)}, {"strain", p.strain}, {"strain_target", p.strain_target},
            {"steps", p.steps}, {"particle_steps_per_s", p.particle_steps_per_s}};
  if (p.rel_error) j["rel_error"] = *p.rel_error;
  return j;
}

Progress progress_from_json(const json& j, const std::string& path) {
  Fields f(j, path);
  Progress p;
  const auto phase = phase_from_string(f.text("phase", true, 16));
  if (!phase) fail(f.sub("phase"), "must be one of preparing, transient, measuring, done", j.at("phase"));
  p.phase = *phase;
  p.strain = f.real("strain", true, 0.0);
  p.strain_target = f.real("strain_target", false, 0.0);
  p.steps = f.integer("steps", false, 0, std::numeric_limits<std::int64_t>::max());
  if (f.take("rel_error", false)) p.rel_error = f.real("rel_error", false, 0.0);
  p.particle_steps_per_s = f.real("particle_steps_per_s", false, 0.0);
  f.finish();
  return p;
}

json to_json(const Hello& m) {
  return {{"worker_id", m.worker_id}, {"version", m.version}, {"cores", m.cores}, {"host", m.host}};
}
json to_json(const Heartbeat& m) {
  json j = json::object();
  if (m.job) put_ref(j, *m.job, true);
  if (m.progress) j["progress"] = to_json(*m.progress);
  return j;
}
json to_json(const Job& m) {
  json j = {{"spec", job_to_json(m.spec)}, {"has_checkpoint", m.has_checkpoint}, {"lease_s", m.lease_s}};
  put_ref(j, m.ref, true);
  if (!m.note.empty()) j["note"] = m.note;
  if (m.warm_start) j["warm_start"] = {{"source", m.warm_start->source}, {"configuration", m.warm_start->configuration}};
  return j;
}
json to_json(const Checkpoint& m) {
  json j = {{"progress", to_json(m.progress)}};
  put_ref(j, m.ref, true);
  return j;
}
json to_json(const ResultMsg& m) {
  json j = {{"result", m.result}};
  if (!m.final_state.empty()) j["final_state"] = m.final_state;
  put_ref(j, m.ref, true);
  return j;
}
json to_json(const Failed& m) {
  json j = {{"reason", m.reason}};
  put_ref(j, m.ref, true);
  return j;
}
json to_json(const Released& m) {
  json j = json::object();
  put_ref(j, m.ref, true);
  return j;
}
json to_json(const Cancel& m) {
  json j = {{"reason", m.reason}};
  put_ref(j, m.ref, false);
  return j;
}
json to_json(const Threads& m) {
  json j = {{"threads", m.threads}};
  put_ref(j, m.ref, false);
  return j;
}
json to_json(const Ack& m) {
  json j = {{"of", m.of}};
  put_ref(j, m.ref, false);
  return j;
}
json to_json(const Nack& m) {
  json j = {{"of", m.of}, {"reason", m.reason}};
  if (!m.ref.job_id.empty()) put_ref(j, m.ref, false);
  if (!m.versions.empty()) j["versions"] = m.versions;
  return j;
}

Envelope encode(const Hello& m) { return envelope(protocol::kHello, to_json(m)); }
Envelope encode(const Ready&) { return envelope(protocol::kReady, json::object()); }
Envelope encode(const Heartbeat& m) { return envelope(protocol::kHeartbeat, to_json(m)); }
Envelope encode(const Job& m, const Blob* checkpoint) {
  Job copy = m;
  copy.has_checkpoint = checkpoint != nullptr;
  Envelope e = envelope(protocol::kJob, to_json(copy));
  if (checkpoint) e.blob = *checkpoint;
  return e;
}
Envelope encode(const Checkpoint& m, const Blob& blob) {
  Envelope e = envelope(protocol::kCheckpoint, to_json(m));
  e.blob = blob;
  return e;
}
Envelope encode(const ResultMsg& m) { return envelope(protocol::kResult, to_json(m)); }
Envelope encode(const Failed& m) { return envelope(protocol::kFailed, to_json(m)); }
Envelope encode(const Released& m) { return envelope(protocol::kReleased, to_json(m)); }
Envelope encode(const Cancel& m) { return envelope(protocol::kCancel, to_json(m)); }
Envelope encode(const Threads& m) { return envelope(protocol::kThreads, to_json(m)); }
Envelope encode(const Ack& m) { return envelope(protocol::kAck, to_json(m)); }
Envelope encode(const Nack& m) { return envelope(protocol::kNack, to_json(m)); }

Hello decode_hello(const json& body) {
  Fields f(body, "hello");
  Hello m;
  m.worker_id = f.printable("worker_id", true, kMaxIdChars, true);
  m.version = static_cast<int>(f.integer("version", true, 1, 1000));
  m.cores = static_cast<int>(f.integer("cores", true, 1, 65536));
  m.host = f.printable("host", false, 256);
  f.finish();
  return m;
}

Ready decode_ready(const json& body) {
  Fields f(body, "ready");
  f.finish();
  return {};
}

Heartbeat decode_heartbeat(const json& body) {
  Fields f(body, "heartbeat");
  Heartbeat m;
  const bool has_job = body.is_object() && (body.contains("job_id") || body.contains("attempt"));
  if (has_job) m.job = take_ref(f, Token::optional);
  if (const json* p = f.take("progress", false)) {
    if (!has_job) throw MessageError("heartbeat.progress: only allowed with job_id and attempt");
    m.progress = progress_from_json(*p, "heartbeat.progress");
  }
  f.finish();
  return m;
}

Job decode_job(const json& body) {
  Fields f(body, "job");
  Job m;
  m.ref = take_ref(f, Token::required);
  const json* spec = f.take("spec", true);
  try {
    m.spec = job_from_json(*spec);
  } catch (const JobError& e) {
    throw MessageError(std::string("job.spec: ") + e.what());
  }
  m.has_checkpoint = f.boolean("has_checkpoint", false);
  m.lease_s = f.real("lease_s", true, 0.0);
  m.note = f.text("note", false, kMaxReasonChars);
  if (const json* w = f.take("warm_start", false)) {
    if (m.has_checkpoint) throw MessageError("job.warm_start: not allowed with has_checkpoint (the checkpoint is the start)");
    Fields wf(*w, "job.warm_start");
    WarmStart ws;
    ws.source = wf.printable("source", true, kMaxIdChars, true);
    ws.configuration = wf.text("configuration", true, protocol::kMaxConfigurationBytes, true);
    wf.finish();
    m.warm_start = std::move(ws);
  }
  f.finish();
  return m;
}

Checkpoint decode_checkpoint(const json& body) {
  Fields f(body, "checkpoint");
  Checkpoint m;
  m.ref = take_ref(f, Token::optional);
  m.progress = progress_from_json(*f.take("progress", true), "checkpoint.progress");
  f.finish();
  return m;
}

ResultMsg decode_result(const json& body) {
  Fields f(body, "result");
  ResultMsg m;
  m.ref = take_ref(f, Token::optional);
  m.result = *f.take("result", true);
  try {
    (void)result_from_json(m.result);
  } catch (const std::exception& e) {
    throw MessageError(std::string("result.result: ") + e.what());
  }
  m.final_state = f.text("final_state", false, protocol::kMaxConfigurationBytes, true);
  f.finish();
  return m;
}

Failed decode_failed(const json& body) {
  Fields f(body, "failed");
  Failed m;
  m.ref = take_ref(f, Token::optional);
  m.reason = f.text("reason", true, kMaxReasonChars, true);
  f.finish();
  return m;
}

Released decode_released(const json& body) {
  Fields f(body, "released");
  Released m;
  m.ref = take_ref(f, Token::optional);
  f.finish();
  return m;
}

Cancel decode_cancel(const json& body) {
  Fields f(body, "cancel");
  Cancel m;
  m.ref = take_ref(f, Token::forbidden);
  m.reason = f.text("reason", false, kMaxReasonChars);
  f.finish();
  return m;
}

Threads decode_threads(const json& body) {
  Fields f(body, "threads");
  Threads m;
  m.ref = take_ref(f, Token::forbidden);
  m.threads = static_cast<int>(f.integer("threads", true, 1, kMaxThreads));
  f.finish();
  return m;
}

namespace {
std::string take_of(Fields& f, const json& body, const char* what) {
  std::string of = f.text("of", true, 16);
  if (!kAckable.count(of))
    fail(std::string(what) + ".of", "must be one of checkpoint, result, failed, released, heartbeat",
         body.at("of"));
  return of;
}
}  // namespace

Ack decode_ack(const json& body) {
  Fields f(body, "ack");
  Ack m;
  m.ref = take_ref(f, Token::forbidden);
  m.of = take_of(f, body, "ack");
  f.finish();
  return m;
}

Nack decode_nack(const json& body) {
  Fields f(body, "nack");
  Nack m;
  if (body.contains("job_id") || body.contains("attempt")) m.ref = take_ref(f, Token::forbidden);
  m.of = f.text("of", true, 16);
  if (!kWorkerCommands.count(m.of))
    fail("nack.of", "must be one of hello, ready, heartbeat, checkpoint, result, failed, released", body.at("of"));
  m.reason = f.text("reason", true, kMaxReasonChars);
  if (const json* v = f.take("versions", false)) {
    if (m.of != "hello") fail("nack.versions", "only allowed in the answer to hello", *v);
    if (!v->is_array() || v->empty() || v->size() > 64)
      fail("nack.versions", "must be a list of 1 to 64 integers in [1, 1000]", *v);
    for (const auto& x : *v) {
      if (!x.is_number_integer() || x.get<std::int64_t>() < 1 || x.get<std::int64_t>() > 1000)
        fail("nack.versions", "must be a list of 1 to 64 integers in [1, 1000]", *v);
      m.versions.push_back(x.get<int>());
    }
  }
  f.finish();
  return m;
}

std::optional<JobRef> job_ref_of(const json& body) {
  if (!body.is_object()) return std::nullopt;
  const auto id = body.find("job_id");
  const auto at = body.find("attempt");
  if (id == body.end() || at == body.end() || !id->is_string() || !at->is_number_integer()) return std::nullopt;
  JobRef r;
  r.job_id = id->get<std::string>();
  if (r.job_id.empty() || r.job_id.size() > kMaxIdChars) return std::nullopt;
  for (const unsigned char c : r.job_id)
    if (c < 0x20 || c > 0x7e) return std::nullopt;
  if (at->is_number_unsigned() && at->get<std::uint64_t>() > static_cast<std::uint64_t>(kMaxAttempt))
    return std::nullopt;
  r.attempt = at->get<std::int64_t>();
  if (r.attempt < 1 || r.attempt > kMaxAttempt) return std::nullopt;
  const auto t = body.find("lease_token");
  if (t != body.end() && t->is_string() && is_token(t->get<std::string>())) r.token = t->get<std::string>();
  return r;
}

bool is_worker_command(const std::string& command) { return kWorkerCommands.count(command) > 0; }

std::string new_lease_token() {
  unsigned char bytes[kTokenChars / 2];
  std::size_t got = 0;
  while (got < sizeof bytes) {
    const ssize_t n = getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("getrandom failed: cannot make a lease token");
    }
    got += static_cast<std::size_t>(n);
  }
  static const char* hex = "0123456789abcdef";
  std::string s;
  for (const unsigned char b : bytes) {
    s += hex[b >> 4];
    s += hex[b & 15];
  }
  return s;
}

json parse_body(const Envelope& e) {
  if (e.body.size() > protocol::kMaxJsonBytes)
    throw MessageError(e.command + ": body of " + std::to_string(e.body.size()) + " bytes exceeds " +
                       std::to_string(protocol::kMaxJsonBytes));
  if (nesting_depth(e.body) > kMaxNesting)
    throw MessageError(e.command + ": body nested deeper than " + std::to_string(kMaxNesting) + " levels");
  json j = json::parse(e.body, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw MessageError(e.command + ": body is not valid JSON");
  if (!j.is_object()) throw MessageError(e.command + ": body must be a JSON object");
  const bool wants_blob = e.command == protocol::kCheckpoint ||
                          (e.command == protocol::kJob && j.value("has_checkpoint", false) == true);
  if (wants_blob && !e.blob) throw MessageError(e.command + ": blob frame missing");
  if (!wants_blob && e.blob) throw MessageError(e.command + ": unexpected blob frame");
  if (e.blob && e.blob->empty()) throw MessageError(e.command + ": empty blob frame");
  return j;
}

void validate(const Envelope& e) {
  const json j = parse_body(e);
  const std::string& c = e.command;
  if (c == protocol::kHello) decode_hello(j);
  else if (c == protocol::kReady) decode_ready(j);
  else if (c == protocol::kHeartbeat) decode_heartbeat(j);
  else if (c == protocol::kJob) decode_job(j);
  else if (c == protocol::kCheckpoint) decode_checkpoint(j);
  else if (c == protocol::kResult) decode_result(j);
  else if (c == protocol::kFailed) decode_failed(j);
  else if (c == protocol::kReleased) decode_released(j);
  else if (c == protocol::kCancel) decode_cancel(j);
  else if (c == protocol::kThreads) decode_threads(j);
  else if (c == protocol::kAck) decode_ack(j);
  else if (c == protocol::kNack) decode_nack(j);
  else throw MessageError("unknown command \"" + c.substr(0, 32) + "\"");
}

}  // namespace rheo::msg
