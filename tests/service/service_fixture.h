#pragma once
// Shared pieces of the service tests: a temporary directory, a broker on its
// own thread (with its own Store connection, as in `serve`), a raw DEALER
// that speaks the protocol frame by frame, a log capture, and a fake job
// runner that produces a valid result without any physics.

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>
#include <zmq.hpp>

#include "common/job_json.h"
#include "common/messages.h"
#include "common/protocol.h"
#include "common/result_json.h"
#include "net/wire.h"
#include "scheduler/broker.h"
#include "scheduler/store.h"
#include "worker/process/worker_process.h"
#include "common/runner_checkpoint.h"

namespace rheo::test {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "rheo-svc-XXXXXX").string();
    path = mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

// Every log line of the process, kept for assertions.
class LogCapture {
 public:
  LogCapture() : sink_(std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(4096)) {
    previous_ = spdlog::default_logger();
    auto logger = std::make_shared<spdlog::logger>("capture", sink_);
    logger->set_level(spdlog::level::info);
    spdlog::set_default_logger(logger);
  }
  ~LogCapture() { spdlog::set_default_logger(previous_); }
  bool contains(const std::string& text) const {
    for (const auto& line : sink_->last_formatted())
      if (line.find(text) != std::string::npos) return true;
    return false;
  }

 private:
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink_;
  std::shared_ptr<spdlog::logger> previous_;
};

// A broker serving a store file on a thread of its own.
class BrokerThread {
 public:
  BrokerThread(const std::string& db, BrokerOptions options) : store_(db) {
    broker_ = std::make_unique<Broker>(store_, ctx_, std::move(options));
    endpoint_ = broker_->endpoint();
    thread_ = std::thread([this] { broker_->run(stop_); });
  }
  ~BrokerThread() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  const std::string& endpoint() const { return endpoint_; }
  zmq::context_t& context() { return ctx_; }

 private:
  zmq::context_t ctx_;
  Store store_;
  std::unique_ptr<Broker> broker_;
  std::string endpoint_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// A worker at the level of frames.
class RawWorker {
 public:
  explicit RawWorker(const std::string& endpoint, const std::string& id = "raw") : sock_(ctx_, zmq::socket_type::dealer), id_(id) {
    sock_.set(zmq::sockopt::linger, 0);
    sock_.connect(endpoint);
  }
  RawWorker(const std::string& endpoint, const std::string& id, const std::string& server_pub,
            const std::string& my_pub, const std::string& my_secret)
      : sock_(ctx_, zmq::socket_type::dealer), id_(id) {
    sock_.set(zmq::sockopt::linger, 0);
    sock_.set(zmq::sockopt::curve_serverkey, server_pub);
    sock_.set(zmq::sockopt::curve_publickey, my_pub);
    sock_.set(zmq::sockopt::curve_secretkey, my_secret);
    sock_.connect(endpoint);
  }
  void send(const msg::Envelope& e) { wire::send(sock_, e); }
  void hello_ready() {
    send(msg::encode(msg::Hello{id_, protocol::kVersion, 1, "test"}));
    send(msg::encode(msg::Ready{}));
  }
  // The next message with `command`, skipping the scheduler's heartbeats.
  std::optional<msg::Envelope> expect(const std::string& command, std::chrono::milliseconds timeout = 3000ms) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      zmq::pollitem_t item{sock_.handle(), 0, ZMQ_POLLIN, 0};
      zmq::poll(&item, 1, std::chrono::milliseconds(50));
      while (auto got = wire::receive(sock_, false)) {
        if (auto* r = std::get_if<wire::Received>(&*got)) {
          if (r->envelope.command == command) return r->envelope;
          if (r->envelope.command != protocol::kHeartbeat) last_other_ = r->envelope.command;
        }
      }
    }
    return std::nullopt;
  }
  zmq::socket_t& socket() { return sock_; }
  const std::string& last_other() const { return last_other_; }

 private:
  zmq::context_t ctx_;
  zmq::socket_t sock_;
  std::string id_;
  std::string last_other_;
};

inline nlohmann::json small_job(double phi, double rate, double strain_max = 0.05) {
  return {{"phi", phi}, {"rate", rate}, {"n", 64}, {"seed", 7}, {"run", {{"strain_max", strain_max}, {"strain_transient_min", strain_max / 5}}}};
}

// A valid result for `spec` without physics: what the store needs to accept
// it (status, job echo with phi and rate) and a headline estimate.
inline Result fake_result(const JobSpec& spec, Status status = Status::converged) {
  Result r;
  r.status = status;
  if (status == Status::unstable) r.reason = "overlap above max_overlap";
  r.strain = spec.run.strain_max;
  r.steps = 10;
  r.target_met = status == Status::converged;  // as the runner sets it (docs/result.md)
  r.observables["sigma"] = {spec.phi * spec.rate, 1e-6, 10};
  r.job = spec;
  r.provenance = current_provenance();
  return r;
}

inline nlohmann::json fake_result_json(const nlohmann::json& spec, Status status = Status::converged) {
  return result_to_json(fake_result(job_from_json(spec), status));
}

// A runner checkpoint the scheduler accepts for `spec` (checksum, magic,
// version, job identity and counters check out; common/runner_checkpoint.h)
// without any physics: `tag` fills the engine part, so that tests can tell
// two blobs apart.
inline Blob test_checkpoint(const nlohmann::json& spec, std::uint8_t tag) {
  RunnerCheckpoint c;
  c.counters.dt = 0.01;
  c.counters.sample_spacing = 0.01;
  c.counters.next_sample_step = 1;
  c.engine = {tag, tag, tag};
  return encode_checkpoint(job_from_json(spec), c);
}

// Polls `pred` until true or timeout.
template <class F>
bool eventually(F pred, std::chrono::milliseconds timeout = 5000ms) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return pred();
}

}  // namespace rheo::test
