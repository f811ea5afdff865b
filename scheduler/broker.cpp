#include "scheduler/broker.h"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "common/job_json.h"
#include "common/log_escape.h"
#include "common/protocol.h"
#include "net/wire.h"
#include "scheduler/lease_checks.h"
#include "scheduler/lease_order.h"
#include "scheduler/store.h"
#include "scheduler/thread_grants.h"
#include "scheduler/warm_start_dispatch.h"

namespace rheo {

using nlohmann::json;
namespace P = protocol;

// The most engine threads one job is granted (as engine::Simulation::kMaxThreads).
constexpr int kMaxThreadGrant = 1024;

namespace {

// A worker's report as the store keeps it.
JobProgress stored_progress(const Progress& p) {
  return {to_string(p.phase), p.strain, p.strain_target, p.rel_error.value_or(-1.0), p.steps,
          p.particle_steps_per_s};
}

}  // namespace

Broker::Broker(Store& store, zmq::context_t& ctx, BrokerOptions options)
    : store_(store), options_(std::move(options)), router_(ctx, zmq::socket_type::router) {
  check_bind_security(options_.bind, options_.curve ? &*options_.curve : nullptr);
  if (options_.curve) {
    zap_ = std::make_unique<ZapHandler>(ctx, options_.curve->authorized_keys_dir);
    make_curve_server(router_, *options_.curve);
  }
  // A peer sending a frame above the bound is disconnected by libzmq before
  // the frame is buffered (protocol.h).
  router_.set(zmq::sockopt::maxmsgsize, options_.max_frame_bytes);
  // Sending to a vanished identity fails instead of vanishing silently, so a
  // job is never "dispatched" into the void.
  router_.set(zmq::sockopt::router_mandatory, 1);
  router_.set(zmq::sockopt::linger, 0);
  router_.bind(options_.bind);
  const auto now = steady::now();
  next_sweep_ = next_beat_ = next_queue_look_ = now;
  spdlog::info("broker: listening on {} (lease {} s, {})", endpoint(), options_.policy.lease_s,
               options_.curve ? "CURVE" : "plain text, local only");
}

Broker::~Broker() = default;

std::string Broker::endpoint() const { return router_.get(zmq::sockopt::last_endpoint); }

void Broker::run(const std::atomic<bool>& stop) {
  while (!stop) step(std::chrono::milliseconds(100));
}

void Broker::step(std::chrono::milliseconds max_wait) {
  const auto now = steady::now();
  auto next = std::min({next_sweep_, next_beat_, now + max_wait});
  if (!waiting_.empty()) next = std::min(next, next_queue_look_);
  const auto wait = std::max(std::chrono::milliseconds(0),
                             std::chrono::duration_cast<std::chrono::milliseconds>(next - now));
  zmq::pollitem_t item{router_.handle(), 0, ZMQ_POLLIN, 0};
  try {
    zmq::poll(&item, 1, wait);
  } catch (const zmq::error_t& e) {
    if (e.num() != EINTR) throw;
  }
  // Drain a bounded batch so deadlines are never starved by a flood.
  for (int k = 0; k < 1000 && (item.revents & ZMQ_POLLIN); ++k) {
    auto got = wire::receive(router_, /*router=*/true);
    if (!got) break;
    if (auto* bad = std::get_if<wire::Malformed>(&*got)) {
      // Not even framed: no command to answer (docs/protocol.md, silences).
      ++counters_.dropped;
      spdlog::warn("broker: dropped message from {}: {}", who(bad->identity), log_escape(bad->reason));
      continue;
    }
    const auto& r = std::get<wire::Received>(*got);
    const Peer peer{r.identity, r.peer_key};
    std::optional<std::string> invalid;  // why the message was refused
    try {
      handle(peer, r.envelope);
    } catch (const msg::MessageError& e) {
      invalid = e.what();
    } catch (const StoreError& e) {
      // The store failed (locked past its busy timeout, disk full): nothing
      // was committed and nothing is answered, so the worker resends what
      // matters (result, checkpoint) after kResendInterval. A nack here
      // would make it drop a good result.
      spdlog::error("broker: store error on {} from {}: {}", log_escape(r.envelope.command), who(r.identity),
                    log_escape(e.what()));
    } catch (const std::exception& e) {
      invalid = e.what();
    }
    if (!invalid) continue;
    try {
      refuse_malformed(peer, r.envelope, *invalid);
    } catch (const std::exception& e) {
      // The refusal itself needed the store and it failed: no answer, as above.
      spdlog::error("broker: store error while refusing {} from {}: {}", log_escape(r.envelope.command, 32),
                    who(r.identity), log_escape(e.what()));
    }
  }
  const auto t = steady::now();
  // A store that fails (disk full, locked past the busy timeout) must not
  // end the loop: the deadline comes round again and the call is retried.
  try {
    if (t >= next_sweep_) {
      next_sweep_ = t + options_.policy.expiry_sweep_interval;
      sweep_leases();
    }
    if (t >= next_beat_) {
      next_beat_ = t + P::kHeartbeatInterval;
      beat_and_purge();
    }
    if (!waiting_.empty() && t >= next_queue_look_) dispatch();
    grant_idle_cores();
  } catch (const StoreError& e) {
    spdlog::error("broker: store error: {}", e.what());
    next_queue_look_ = t + options_.policy.queue_poll_interval;
  }
}

void Broker::handle(const Peer& peer, const msg::Envelope& e) {
  if (auto it = workers_.find(peer.identity); it != workers_.end()) it->second.last_seen = steady::now();
  const std::string& c = e.command;
  if (!msg::is_worker_command(c))
    throw msg::MessageError("unknown command \"" + c + "\" (not one a worker sends)");
  const json body = msg::parse_body(e);
  if (c == P::kHello) on_hello(peer, body);
  else if (c == P::kReady) on_ready(peer, body);
  else if (c == P::kHeartbeat) on_heartbeat(peer, body);
  else if (c == P::kCheckpoint) on_checkpoint(peer, body, *e.blob);
  else if (c == P::kResult) on_result(peer, body);
  else if (c == P::kFailed) on_failed(peer, body);
  else if (c == P::kReleased) on_released(peer, body);
}

void Broker::refuse_malformed(const Peer& peer, const msg::Envelope& e, const std::string& why) {
  ++counters_.dropped;
  spdlog::warn("broker: dropped {} from {}: {}", log_escape(e.command, 32), who(peer.identity), log_escape(why));
  // An unknown command is not answered: there is no command to name, and
  // answering garbage would turn the scheduler into an amplifier.
  if (!msg::is_worker_command(e.command)) return;
  std::optional<msg::JobRef> ref;
  try {
    ref = msg::job_ref_of(msg::parse_body(e));
  } catch (const std::exception&) {
    // The body itself is the problem (not JSON, too large, too deep).
  }
  if (e.command == P::kResult && ref) return invalid_result(peer, *ref, why);
  nack(peer.identity, ref.value_or(msg::JobRef{}), e.command, why);
}

std::string Broker::authorize(const Peer& peer, const msg::JobRef& ref) {
  const auto job = store_.job(ref.job_id);
  // Unknown job or an older attempt: the store refuses it as stale, and
  // nothing changes either way.
  if (!job || job->attempt != ref.attempt) return "";
  const auto b = store_.lease_binding(ref.job_id);
  if (!b || b->attempt != ref.attempt) {
    ++counters_.refused_foreign;
    return "attempt " + std::to_string(ref.attempt) + " of job " + ref.job_id +
           " has no lease binding (leased by an older scheduler); it will expire and be handed out again";
  }
  if (options_.curve && b->peer_key != peer.key) {
    ++counters_.refused_foreign;
    return "lease held by another CURVE key";
  }
  const auto h = holders_.find(ref.job_id);
  if (h != holders_.end() && h->second == peer.identity) return "";
  // Constant time in the token's content.
  bool same = ref.token.size() == b->token.size() && !b->token.empty();
  if (same) {
    unsigned char diff = 0;
    for (std::size_t k = 0; k < b->token.size(); ++k) diff |= static_cast<unsigned char>(ref.token[k] ^ b->token[k]);
    same = diff == 0;
  }
  if (same) {
    holders_[ref.job_id] = peer.identity;
    spdlog::info("broker: job {} attempt {} reclaimed by {} with its lease token", ref.job_id, ref.attempt,
                 who(peer.identity));
    return "";
  }
  ++counters_.refused_foreign;
  return ref.token.empty() ? "lease held by another connection (no lease_token)"
                           : "lease held by another connection (wrong lease_token)";
}

void Broker::invalid_result(const Peer& peer, const msg::JobRef& ref, const std::string& why) {
  if (const std::string no = authorize(peer, ref); !no.empty()) {
    spdlog::warn("broker: refused result for job {} attempt {} from {}: {}", log_escape(ref.job_id), ref.attempt,
                 who(peer.identity), no);
    return nack(peer.identity, ref, P::kResult, no);
  }
  const auto job = store_.job(ref.job_id);
  if (!job || job->state != JobState::running || job->attempt != ref.attempt) {
    ++counters_.refused_stale;
    return nack(peer.identity, ref, P::kResult,
                "invalid result: " + why + (job ? std::string("; job is ") + to_string(job->state) : ""));
  }
  const int count = static_cast<int>(store_.job_events(ref.job_id, kInvalidResultEvent).size()) + 1;
  store_.log_event(ref.job_id, kInvalidResultEvent, "attempt " + std::to_string(ref.attempt) + ": " + why);
  ++counters_.invalid_results;
  std::string outcome;
  if (count >= kMaxInvalidResults) {
    store_.fail(ref.job_id, ref.attempt,
                "invalid result (" + std::to_string(count) + " invalid results): " + why);
    outcome = "job failed after " + std::to_string(count) + " invalid results";
  } else {
    store_.release(ref.job_id, ref.attempt, "invalid result: " + why);
    outcome = "job re-queued for another attempt (" + std::to_string(count) + " of " +
              std::to_string(kMaxInvalidResults) + " invalid results)";
    next_queue_look_ = steady::now();
  }
  spdlog::warn("broker: invalid result for job {} attempt {} from {}: {}; {}", ref.job_id, ref.attempt,
               who(peer.identity), log_escape(why), outcome);
  nack(peer.identity, ref, P::kResult, "invalid result: " + why + "; " + outcome);
}

std::string Broker::who(const std::string& identity) const {
  auto it = workers_.find(identity);
  if (it != workers_.end()) return log_escape(it->second.worker_id, 128);
  return "connection " + wire::printable(identity);
}

void Broker::on_hello(const Peer& peer, const json& body) {
  const std::string& identity = peer.identity;
  const msg::Hello h = msg::decode_hello(body);
  if (h.version != P::kVersion) {
    const std::string why = "hello.version: this scheduler speaks protocol " + std::to_string(P::kVersion) +
                            " (got " + std::to_string(h.version) + ")";
    ++counters_.dropped;
    spdlog::warn("broker: refused hello from {} ({}): {}", log_escape(h.worker_id, 128), wire::printable(identity),
                 why);
    return nack(identity, {}, P::kHello, why, {P::kVersion});
  }
  // A worker that reconnected (new socket, new identity) replaces its old
  // entry; its job keeps its lease, which is keyed by job and attempt.
  for (auto it = workers_.begin(); it != workers_.end();) {
    if (it->second.worker_id == h.worker_id && it->first != identity) {
      waiting_.erase(std::remove(waiting_.begin(), waiting_.end(), it->first), waiting_.end());
      it = workers_.erase(it);
    } else {
      ++it;
    }
  }
  Worker& w = workers_[identity];
  w.identity = identity;
  w.key = peer.key;
  w.worker_id = h.worker_id;
  w.host = h.host;
  w.cores = h.cores;
  w.threads = h.cores;
  w.last_seen = steady::now();
  spdlog::info("broker: hello from worker {} on {} ({} cores)", log_escape(h.worker_id, 128), log_escape(h.host, 256),
               h.cores);
}

void Broker::on_ready(const Peer& peer, const json& body) {
  const std::string& identity = peer.identity;
  msg::decode_ready(body);
  auto it = workers_.find(identity);
  if (it == workers_.end()) throw msg::MessageError("ready before hello");
  it->second.job.reset();
  if (!it->second.waiting) {
    it->second.waiting = true;
    waiting_.push_back(identity);
  }
  // A fresh request: try the queue now rather than at the next poll tick.
  next_queue_look_ = steady::now();
}

void Broker::on_heartbeat(const Peer& peer, const json& body) {
  const std::string& identity = peer.identity;
  const msg::Heartbeat hb = msg::decode_heartbeat(body);
  ++counters_.heartbeats;
  if (auto w = workers_.find(identity); w != workers_.end()) {
    if (!hb.job) w->second.job.reset();
    else if (!w->second.job || w->second.job->job_id != hb.job->job_id || w->second.job->attempt != hb.job->attempt) {
      w->second.job = msg::JobRef{hb.job->job_id, hb.job->attempt, {}};
      w->second.particles = 0;  // a lease taken over by a reconnect: its size is not at hand
      w->second.threads = w->second.cores;
    }
  }
  if (!hb.job) return;
  if (const std::string no = authorize(peer, *hb.job); !no.empty()) {
    spdlog::warn("broker: refused heartbeat for job {} attempt {} from {}: {}", hb.job->job_id, hb.job->attempt,
                 who(identity), no);
    return nack(identity, *hb.job, P::kHeartbeat, no);
  }
  const JobProgress p = hb.progress ? stored_progress(*hb.progress) : JobProgress{};
  const Verdict v = store_.renew(hb.job->job_id, hb.job->attempt, p, options_.policy.lease_s);
  if (!v) refuse(identity, *hb.job, P::kHeartbeat, v.reason);
}

void Broker::on_checkpoint(const Peer& peer, const json& body, const Blob& blob) {
  const std::string& identity = peer.identity;
  const msg::Checkpoint m = msg::decode_checkpoint(body);
  if (const std::string no = authorize(peer, m.ref); !no.empty()) {
    spdlog::warn("broker: refused checkpoint for job {} attempt {} from {}: {}", m.ref.job_id, m.ref.attempt,
                 who(identity), no);
    return nack(identity, m.ref, P::kCheckpoint, no);
  }
  // Validated on receipt against the spec as leased: a blob the worker could
  // not resume from is refused now rather than found at the next lease.
  if (const auto b = store_.lease_binding(m.ref.job_id); b && b->attempt == m.ref.attempt) {
    std::string problem;
    try {
      problem = checkpoint_problem(job_from_json(json::parse(b->spec)), blob);
    } catch (const std::exception& e) {
      problem = std::string("leased spec unreadable: ") + e.what();
    }
    if (!problem.empty()) {
      ++counters_.checkpoints_refused;
      spdlog::warn("broker: refused checkpoint for job {} attempt {} from {}: {}", m.ref.job_id, m.ref.attempt,
                   who(identity), log_escape(problem));
      return nack(identity, m.ref, P::kCheckpoint, problem);
    }
  }
  // Stored (committed) before the ack leaves: an acked checkpoint survives a
  // scheduler crash.
  const Verdict v = store_.store_checkpoint(m.ref.job_id, m.ref.attempt, m.progress.strain, blob);
  if (!v) return refuse(identity, m.ref, P::kCheckpoint, v.reason);
  store_.renew(m.ref.job_id, m.ref.attempt, stored_progress(m.progress), options_.policy.lease_s);
  ++counters_.checkpoints_stored;
  ack(identity, m.ref, P::kCheckpoint);
}

void Broker::on_result(const Peer& peer, const json& body) {
  const std::string& identity = peer.identity;
  msg::ResultMsg m = msg::decode_result(body);
  const auto job = store_.job(m.ref.job_id);
  if (!job) return refuse(identity, m.ref, P::kResult, "unknown job");
  if (const std::string no = authorize(peer, m.ref); !no.empty()) {
    spdlog::warn("broker: refused result for job {} attempt {} from {}: {}", m.ref.job_id, m.ref.attempt,
                 who(identity), no);
    return nack(identity, m.ref, P::kResult, no);
  }
  const std::optional<WarmStartRecord> warm = store_.warm_start_of(m.ref.job_id);
  // The echo and the fields, against the lease as handed out. Checked for the
  // live attempt only: a duplicate of a stored result is acked as before.
  if (job->state == JobState::running && job->attempt == m.ref.attempt) {
    if (const auto b = store_.lease_binding(m.ref.job_id); b && b->attempt == m.ref.attempt) {
      json leased;
      try {
        leased = json::parse(b->spec);
      } catch (const std::exception&) {
      }
      std::string problem = result_problem(m.result, leased, warm.has_value());
      if (problem.empty() && !m.final_state.empty()) problem = final_state_problem(m.final_state, leased);
      if (!problem.empty()) return invalid_result(peer, m.ref, problem);
    }
  }
  const bool retry_job = m.result.contains("job") && wants_retry(m.result["job"]);
  std::optional<RetryRecord> retried;
  if (retry_job) retried = store_.retry_of(m.ref.job_id);
  // A live attempt's blow-up, retried once with dt halved (lease_policy.h)
  // from the job's latest checkpoint: the last good state the runner handed
  // over just before this result. The decision and the re-queue are one
  // transaction (Store::retry), so a crash leaves either a running lease
  // that expires or a queued job marked for the retry.
  if (job->state == JobState::running && job->attempt == m.ref.attempt &&
      should_retry_halved_dt(m.result, retried.has_value())) {
    const auto cp = store_.checkpoint(m.ref.job_id);
    const std::string why = retry_event_text(m.ref.attempt, m.result.value("reason", std::string("no reason")),
                                             cp ? std::optional<double>(cp->strain) : std::nullopt);
    const Verdict v = store_.retry(m.ref.job_id, m.ref.attempt, why);
    if (!v) return refuse(identity, m.ref, P::kResult, v.reason);
    ++counters_.retried;
    spdlog::warn("broker: job {} {}", m.ref.job_id, why);
    next_queue_look_ = steady::now();
    return ack(identity, m.ref, P::kResult);
  }
  if (retried) m.result["notes"]["retry"] = retried->text;
  if (warm) m.result["notes"]["warm_start"] = warm->source_id;  // the job it started from
  // Committed before the ack: an acked result is on disk, with the final
  // state a warm start of its chain hands on.
  const Verdict v = store_.complete(m.ref.job_id, m.ref.attempt, m.result.dump(), nullptr,
                                    m.final_state.empty() ? nullptr : &m.final_state);
  if (!v) return refuse(identity, m.ref, P::kResult, v.reason);
  if (v.reason != "duplicate") {
    ++counters_.results_stored;
    spdlog::info("broker: job {} attempt {} {} ({})", m.ref.job_id, m.ref.attempt,
                 m.result.value("status", std::string("?")), who(identity));
  }
  ack(identity, m.ref, P::kResult);
}

void Broker::on_failed(const Peer& peer, const json& body) {
  const std::string& identity = peer.identity;
  const msg::Failed m = msg::decode_failed(body);
  if (const std::string no = authorize(peer, m.ref); !no.empty()) {
    spdlog::warn("broker: refused failed for job {} attempt {} from {}: {}", m.ref.job_id, m.ref.attempt,
                 who(identity), no);
    return nack(identity, m.ref, P::kFailed, no);
  }
  const Verdict v = store_.fail(m.ref.job_id, m.ref.attempt, m.reason);
  if (!v) return refuse(identity, m.ref, P::kFailed, v.reason);
  ++counters_.failed;
  spdlog::warn("broker: job {} attempt {} failed: {}", m.ref.job_id, m.ref.attempt, log_escape(m.reason));
  ack(identity, m.ref, P::kFailed);
}

void Broker::on_released(const Peer& peer, const json& body) {
  const std::string& identity = peer.identity;
  const msg::Released m = msg::decode_released(body);
  if (const std::string no = authorize(peer, m.ref); !no.empty()) {
    spdlog::warn("broker: refused released for job {} attempt {} from {}: {}", m.ref.job_id, m.ref.attempt,
                 who(identity), no);
    return nack(identity, m.ref, P::kReleased, no);
  }
  const Verdict v = store_.release(m.ref.job_id, m.ref.attempt, "released by worker " + who(identity));
  if (!v) return refuse(identity, m.ref, P::kReleased, v.reason);
  ++counters_.released;
  spdlog::info("broker: job {} attempt {} handed back by {}", m.ref.job_id, m.ref.attempt, who(identity));
  next_queue_look_ = steady::now();
  ack(identity, m.ref, P::kReleased);
}

void Broker::refuse(const std::string& identity, const msg::JobRef& ref, const char* of, const std::string& why) {
  ++counters_.refused_stale;
  const auto job = store_.job(ref.job_id);
  if (job && job->state == JobState::cancelled) {
    spdlog::info("broker: job {} is cancelled; telling {}", ref.job_id, who(identity));
    reply(identity, msg::encode(msg::Cancel{{ref.job_id, ref.attempt, {}}, job->reason}));
    return;
  }
  spdlog::warn("broker: refused {} for job {} attempt {} from {}: {}", of, ref.job_id, ref.attempt,
               who(identity), log_escape(why));
  nack(identity, ref, of, why);
}

void Broker::dispatch() {
  while (!waiting_.empty()) {
    const std::string identity = waiting_.front();
    auto it = workers_.find(identity);
    if (it == workers_.end() || !it->second.waiting) {
      waiting_.pop_front();
      continue;
    }
    std::optional<Lease> lease;
    try {
      // Jobs of warm-start sweeps wait for their chain's higher rates.
      lease = store_.lease_next(it->second.worker_id, options_.policy.lease_s,
                                [this](const QueuedJob& q) { return warm_start::held_back(store_, q); },
                                options_.policy.order == schedule::Order::lpt ? lpt_pick(store_) : QueuePick{});
    } catch (const StoreError& e) {
      spdlog::error("broker: lease_next: {}", e.what());
    }
    if (!lease) {
      next_queue_look_ = steady::now() + options_.policy.queue_poll_interval;
      return;
    }
    waiting_.pop_front();
    it->second.waiting = false;
    msg::Job job;
    job.ref = {lease->job_id, lease->attempt, {}};
    job.lease_s = options_.policy.lease_s;
    json spec = lease->spec;
    // A retried job keeps its checkpoint (lease_policy.h): the runner
    // continues it at the halved dt.
    if (wants_retry(spec) && store_.retry_of(lease->job_id)) {
      spec = halved_dt_spec(spec);
      job.note = "retry with dt halved after an unstable run";
    }
    // Warm start (scheduler/warm_start_dispatch.h): a start chosen now or
    // at an earlier lease.
    const warm_start::Start start = warm_start::start_for(store_, *lease, spec);
    spec = start.spec;
    try {
      job.spec = job_from_json(spec);
    } catch (const JobError& e) {
      // Cannot happen for a spec the store validated; never hand it out.
      store_.fail(lease->job_id, lease->attempt, std::string("stored spec invalid: ") + e.what());
      continue;
    }
    // A stored checkpoint the worker could not resume from costs that
    // checkpoint, not the job: it is discarded and the job starts afresh
    // (the store keeps only the latest checkpoint of a job).
    if (lease->checkpoint) {
      if (const std::string problem = checkpoint_problem(job.spec, *lease->checkpoint); !problem.empty()) {
        ++counters_.checkpoints_discarded;
        spdlog::warn("broker: job {}: stored checkpoint at strain {} cannot be restored ({}); discarded, the job "
                     "starts from the beginning",
                     lease->job_id, lease->checkpoint_strain, problem);
        store_.discard_checkpoint(lease->job_id, "cannot be restored (" + problem + "); the job starts afresh");
        lease->checkpoint.reset();
      }
    }
    // A warm start's configuration goes with a lease that has no checkpoint
    // to resume from: the first one, and any after its checkpoint was lost.
    if (start.configuration && !lease->checkpoint) job.warm_start = msg::WarmStart{start.source_id, *start.configuration};
    // The lease belongs to this connection (and key); the token lets the
    // same worker reclaim it from a new connection.
    job.ref.token = msg::new_lease_token();
    const Verdict bound = store_.bind_lease(
        lease->job_id, lease->attempt,
        LeaseBinding{lease->attempt, job.ref.token, it->second.key, job_to_json(job.spec).dump()});
    if (!bound) {
      spdlog::warn("broker: job {} attempt {}: {}; not handed out", lease->job_id, lease->attempt, bound.reason);
      continue;
    }
    holders_[lease->job_id] = identity;
    it->second.job = msg::JobRef{lease->job_id, lease->attempt, {}};
    it->second.particles = job.spec.n;
    it->second.threads = it->second.cores;
    const Blob* blob = lease->checkpoint ? &*lease->checkpoint : nullptr;
    if (!wire::send(router_, msg::encode(job, blob), &identity)) {
      spdlog::warn("broker: worker {} vanished before job {} reached it; re-queued", it->second.worker_id,
                   lease->job_id);
      store_.release(lease->job_id, lease->attempt, "worker unreachable at dispatch");
      workers_.erase(it);
      continue;
    }
    ++counters_.dispatched;
    spdlog::info("broker: job {} attempt {} -> {}{}", lease->job_id, lease->attempt, it->second.worker_id,
                 blob ? " (from checkpoint at strain " + std::to_string(lease->checkpoint_strain) + ")"
                      : (job.warm_start ? " (warm start from job " + job.warm_start->source + ")" : ""));
  }
}

void Broker::grant_idle_cores() {
  std::vector<WorkerCores> table;
  table.reserve(workers_.size());
  for (const auto& [identity, w] : workers_)
    table.push_back({identity, w.host, w.cores, w.job.has_value(), w.waiting && !w.job, w.particles});
  for (const auto& [identity, threads] : grant_threads(table, kMaxThreadGrant)) {
    Worker& w = workers_.at(identity);
    if (threads == w.threads) continue;
    w.threads = threads;
    spdlog::info("broker: job {} attempt {} on {}: {} engine threads ({} idle cores on {})", w.job->job_id,
                 w.job->attempt, who(identity), threads, threads - w.cores, log_escape(w.host, 256));
    reply(identity, msg::encode(msg::Threads{*w.job, threads}));
  }
}

void Broker::sweep_leases() {
  std::vector<Requeued> expired;
  try {
    expired = store_.expire_leases();
  } catch (const StoreError& e) {
    spdlog::error("broker: expire_leases: {}", e.what());
    return;
  }
  for (const auto& r : expired) {
    ++counters_.expired;
    spdlog::warn("broker: lease of job {} attempt {} ({}) expired; re-queued{}", r.job_id, r.attempt, r.worker,
                 r.has_checkpoint ? " with its checkpoint" : "");
  }
  if (!expired.empty()) next_queue_look_ = steady::now();
}

void Broker::beat_and_purge() {
  const auto now = steady::now();
  const auto dead_after = P::kHeartbeatInterval * P::kLiveness;
  for (auto it = workers_.begin(); it != workers_.end();) {
    if (now - it->second.last_seen > dead_after) {
      // Forget the connection only: a job it holds keeps its lease until the
      // lease expires or the worker comes back on a new connection.
      spdlog::info("broker: worker {} silent for {} heartbeats; forgotten", it->second.worker_id, P::kLiveness);
      waiting_.erase(std::remove(waiting_.begin(), waiting_.end(), it->first), waiting_.end());
      it = workers_.erase(it);
      continue;
    }
    if (!wire::send(router_, msg::encode(msg::Heartbeat{}), &it->first)) {
      waiting_.erase(std::remove(waiting_.begin(), waiting_.end(), it->first), waiting_.end());
      it = workers_.erase(it);
      continue;
    }
    ++it;
  }
}

void Broker::reply(const std::string& identity, const msg::Envelope& e) {
  if (!wire::send(router_, e, &identity))
    spdlog::info("broker: {} to {} not delivered (peer gone)", e.command, who(identity));
}

void Broker::ack(const std::string& identity, const msg::JobRef& ref, const char* of) {
  reply(identity, msg::encode(msg::Ack{ref, of}));
}

void Broker::nack(const std::string& identity, const msg::JobRef& ref, const std::string& of, const std::string& why,
                  std::vector<int> versions) {
  // Never echo a token back; keep the reason within the message bound.
  msg::Nack n{{ref.job_id, ref.attempt, {}}, of, why.substr(0, 4000), std::move(versions)};
  reply(identity, msg::encode(n));
}

}  // namespace rheo
