#pragma once
// The broker: one ZeroMQ ROUTER socket and one poll loop with deadlines
// (ZeroMQ guide, Majordomo / Paranoid Pirate). It hands queued jobs to
// waiting workers, renews leases on heartbeats, stores checkpoints and
// results before acknowledging them, sweeps expired leases back into the
// queue, and refuses anything stale or malformed with a log line. All state
// that matters lives in the Store; the broker's own tables (which worker is
// connected, who waits, which connection holds which lease) are rebuilt from
// hellos and lease tokens after a restart.
//
// Trust (docs/protocol.md, "Who may act on a lease"): a lease belongs to the
// connection that took it and, under CURVE, to its key. heartbeat,
// checkpoint, result, failed and released from any other connection are
// refused with a nack unless they carry the lease token handed out with the
// job (a reconnected worker), and change nothing. Every message a worker
// sends gets exactly one answer or the silence docs/protocol.md lists.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <zmq.hpp>

#include "common/messages.h"
#include "scheduler/curve_auth.h"
#include "scheduler/lease_policy.h"

namespace rheo {

class Store;

struct BrokerOptions {
  std::string bind = "tcp://127.0.0.1:5555";
  LeasePolicy policy;
  std::optional<CurveServerConfig> curve;  // required for a non-loopback tcp bind
  std::int64_t max_frame_bytes = protocol::kMaxFrameBytes;  // ZMQ_MAXMSGSIZE (tests lower it)
};

// What the broker has done, for tests, `serve` logs and the benchmark.
struct BrokerCounters {
  std::int64_t dispatched = 0;
  std::int64_t results_stored = 0;
  std::int64_t checkpoints_stored = 0;
  std::int64_t heartbeats = 0;
  std::int64_t released = 0;
  std::int64_t failed = 0;
  std::int64_t retried = 0;
  std::int64_t expired = 0;
  std::int64_t refused_stale = 0;  // nacked: stale attempt, not running, ...
  std::int64_t refused_foreign = 0;  // nacked: the lease belongs to another connection or key
  std::int64_t invalid_results = 0;  // nacked and the job released / failed (lease_policy.h)
  std::int64_t checkpoints_refused = 0;   // nacked on receipt: the blob does not check out
  std::int64_t checkpoints_discarded = 0; // at lease time: the stored blob cannot be restored
  std::int64_t dropped = 0;        // malformed, invalid, oversized, unknown command
};

class Broker {
 public:
  // Checks the bind policy (throws std::invalid_argument), starts the ZAP
  // handler when CURVE is configured, and binds (throws zmq::error_t).
  Broker(Store& store, zmq::context_t& ctx, BrokerOptions options);
  ~Broker();
  Broker(const Broker&) = delete;
  Broker& operator=(const Broker&) = delete;

  // The endpoint actually bound (resolves tcp://127.0.0.1:* to its port).
  std::string endpoint() const;

  // Serves until `stop` becomes true; looks at it at least every 100 ms.
  void run(const std::atomic<bool>& stop);
  // One pass of the loop: waits up to `max_wait` for input, then handles
  // input and due deadlines. run() is this in a loop; tests may step.
  void step(std::chrono::milliseconds max_wait);

  const BrokerCounters& counters() const { return counters_; }

 private:
  using steady = std::chrono::steady_clock;

  // Who sent a message: its routing identity and, under CURVE, its key.
  struct Peer {
    std::string identity;
    std::string key;
  };

  struct Worker {
    std::string identity;   // routing id of its current connection
    std::string key;        // CURVE public key of that connection ("" in plain text)
    std::string worker_id;  // from hello
    std::string host;       // from hello
    int cores = 1;
    steady::time_point last_seen;
    bool waiting = false;  // sent ready, has no job from us yet
    // The job it runs, as its heartbeats say (set at dispatch, cleared by
    // ready, result, failed, released), and the engine threads that job was
    // last told to use (its own cores until a thread grant).
    std::optional<msg::JobRef> job;
    int particles = 0;  // N of that job (0: not known here)
    int threads = 1;
  };

  void handle(const Peer& peer, const msg::Envelope& e);
  void on_hello(const Peer& peer, const nlohmann::json& body);
  void on_ready(const Peer& peer, const nlohmann::json& body);
  void on_heartbeat(const Peer& peer, const nlohmann::json& body);
  void on_checkpoint(const Peer& peer, const nlohmann::json& body, const Blob& blob);
  void on_result(const Peer& peer, const nlohmann::json& body);
  void on_failed(const Peer& peer, const nlohmann::json& body);
  void on_released(const Peer& peer, const nlohmann::json& body);
  // A message that did not decode: a nack naming the reason (and the job,
  // when the body names one), or silence for what is not a worker command.
  void refuse_malformed(const Peer& peer, const msg::Envelope& e, const std::string& why);
  // "" when `peer` may act on the lease (job, attempt), else why not. A
  // message with the lease token rebinds the lease to its connection.
  std::string authorize(const Peer& peer, const msg::JobRef& ref);
  // The lease holder sent an invalid result: nack, and the job leaves
  // running (lease_policy.h, kMaxInvalidResults).
  void invalid_result(const Peer& peer, const msg::JobRef& ref, const std::string& why);

  void dispatch();
  // Lends idle workers' cores to the jobs still running on their host
  // (scheduler/thread_grants.h) and sends each changed grant.
  void grant_idle_cores();
  void sweep_leases();
  void beat_and_purge();
  void reply(const std::string& identity, const msg::Envelope& e);
  void ack(const std::string& identity, const msg::JobRef& ref, const char* of);
  void nack(const std::string& identity, const msg::JobRef& ref, const std::string& of, const std::string& why,
            std::vector<int> versions = {});
  // After a refused job message: cancel if the job was cancelled, else nack.
  void refuse(const std::string& identity, const msg::JobRef& ref, const char* of, const std::string& why);
  std::string who(const std::string& identity) const;

  Store& store_;
  BrokerOptions options_;
  std::unique_ptr<ZapHandler> zap_;
  zmq::socket_t router_;
  std::map<std::string, Worker> workers_;  // by routing identity
  std::deque<std::string> waiting_;         // identities, first come first served
  std::map<std::string, std::string> holders_;  // job id -> identity holding its lease
  BrokerCounters counters_;
  steady::time_point next_sweep_, next_beat_, next_queue_look_;
};

}  // namespace rheo
