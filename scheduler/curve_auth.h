#pragma once
// CURVE on the scheduler side: the server key pair, the bind policy (plain
// text only on loopback or ipc) and a ZAP handler that admits only workers
// whose public key is in a directory of authorised keys (one Z85 key per
// file, net/curve_keys.h). ZeroMQ RFC 27 (ZAP): the handler is a
// REP socket on inproc://zeromq.zap.01 in the same context as the server.

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include <zmq.hpp>

namespace rheo {

struct CurveServerConfig {
  std::string secret_key_file;      // --curve-secret FILE (PREFIX.key from keygen)
  std::string authorized_keys_dir;  // --authorized-keys DIR
};

// True for ipc:// and inproc:// endpoints and tcp on a loopback address
// (127.0.0.0/8, ::1, localhost).
bool endpoint_is_local(const std::string& endpoint);

// Throws std::invalid_argument with a one-line reason when a non-local tcp
// bind has no CURVE configuration, or the configuration is incomplete.
void check_bind_security(const std::string& endpoint, const CurveServerConfig* curve);

// Makes `socket` a CURVE server with the secret key in the config's file
// (throws curve::KeyError with the path) under ZAP domain "rheosweep".
void make_curve_server(zmq::socket_t& socket, const CurveServerConfig& config);

// The ZAP handler: binds in the constructor (so it exists before the server
// socket binds) and answers on its own thread until destroyed. The key
// directory is read at every handshake, so a key added while the scheduler
// runs is honoured without a restart. Each refusal is logged with the key
// and the peer address.
class ZapHandler {
 public:
  ZapHandler(zmq::context_t& ctx, std::string authorized_keys_dir);
  ~ZapHandler();
  ZapHandler(const ZapHandler&) = delete;
  ZapHandler& operator=(const ZapHandler&) = delete;

  std::int64_t accepted() const { return accepted_; }
  std::int64_t rejected() const { return rejected_; }

  // Whether `public_z85` is in the directory now.
  static bool is_authorized(const std::string& dir, const std::string& public_z85);

 private:
  void loop();

  zmq::socket_t rep_;
  std::string dir_;
  std::atomic<bool> stop_{false};
  std::atomic<std::int64_t> accepted_{0}, rejected_{0};
  std::thread thread_;
};

}  // namespace rheo
