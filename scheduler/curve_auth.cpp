#include "scheduler/curve_auth.h"

#include <filesystem>
#include <stdexcept>
#include <vector>

#include <spdlog/spdlog.h>
#include <zmq_addon.hpp>

#include "net/curve_keys.h"

namespace rheo {

namespace fs = std::filesystem;

namespace {
constexpr const char* kZapEndpoint = "inproc://zeromq.zap.01";
constexpr const char* kZapDomain = "rheosweep";
}  // namespace

bool endpoint_is_local(const std::string& endpoint) {
  if (endpoint.rfind("ipc://", 0) == 0 || endpoint.rfind("inproc://", 0) == 0) return true;
  if (endpoint.rfind("tcp://", 0) != 0) return false;
  std::string host = endpoint.substr(6);
  // tcp://[::1]:port or tcp://host:port
  if (!host.empty() && host.front() == '[') {
    const auto close = host.find(']');
    if (close == std::string::npos) return false;
    host = host.substr(1, close - 1);
    return host == "::1";
  }
  const auto colon = host.rfind(':');
  if (colon != std::string::npos) host = host.substr(0, colon);
  // An interface name (tcp://lo:5555) is not resolved here: only addresses.
  return host == "localhost" || host.rfind("127.", 0) == 0;
}

void check_bind_security(const std::string& endpoint, const CurveServerConfig* curve) {
  if (curve) {
    if (curve->secret_key_file.empty() || curve->authorized_keys_dir.empty())
      throw std::invalid_argument("CURVE needs both --curve-secret FILE and --authorized-keys DIR");
    if (!fs::is_directory(curve->authorized_keys_dir))
      throw std::invalid_argument("--authorized-keys: " + curve->authorized_keys_dir + " is not a directory");
    return;
  }
  if (!endpoint_is_local(endpoint))
    throw std::invalid_argument("--bind " + endpoint +
                                ": a non-loopback tcp bind requires CURVE (--curve-secret FILE "
                                "--authorized-keys DIR); plain text is allowed on 127.0.0.1, ::1 or ipc://");
}

void make_curve_server(zmq::socket_t& socket, const CurveServerConfig& config) {
  const std::string secret = curve::read_key_file(config.secret_key_file);
  socket.set(zmq::sockopt::curve_server, 1);
  socket.set(zmq::sockopt::curve_secretkey, secret);
  socket.set(zmq::sockopt::zap_domain, kZapDomain);
  // The ZapHandler is bound before this socket binds (Broker's constructor),
  // so no handshake is ever answered by "no handler, allow".
}

bool ZapHandler::is_authorized(const std::string& dir, const std::string& public_z85) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file(ec)) continue;
    try {
      if (curve::read_key_file(entry.path().string()) == public_z85) return true;
    } catch (const curve::KeyError&) {
      // A stray file (README, editor backup) is not a key; skip it.
    }
  }
  return false;
}

ZapHandler::ZapHandler(zmq::context_t& ctx, std::string authorized_keys_dir)
    : rep_(ctx, zmq::socket_type::rep), dir_(std::move(authorized_keys_dir)) {
  rep_.set(zmq::sockopt::linger, 0);
  rep_.bind(kZapEndpoint);
  thread_ = std::thread([this] { loop(); });
}

ZapHandler::~ZapHandler() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void ZapHandler::loop() {
  while (!stop_) {
    zmq::pollitem_t item{rep_.handle(), 0, ZMQ_POLLIN, 0};
    try {
      zmq::poll(&item, 1, std::chrono::milliseconds(100));
    } catch (const zmq::error_t&) {
      continue;  // EINTR
    }
    if (!(item.revents & ZMQ_POLLIN)) continue;
    std::vector<zmq::message_t> req;
    if (!zmq::recv_multipart(rep_, std::back_inserter(req))) continue;
    // RFC 27 request: version, request id, domain, address, identity,
    // mechanism, credentials...
    std::string status = "400", text = "malformed ZAP request", user;
    std::string request_id = req.size() > 1 ? req[1].to_string() : "";
    if (req.size() >= 6) {
      const std::string address = req[3].to_string();
      const std::string mechanism = req[5].to_string();
      if (mechanism != "CURVE" || req.size() < 7 || req[6].size() != 32) {
        text = "CURVE required";
        spdlog::warn("zap: refused {} from {}: mechanism {} (CURVE required)", "connection", address, mechanism);
      } else {
        const std::string key = curve::z85_of_binary(static_cast<const unsigned char*>(req[6].data()));
        if (is_authorized(dir_, key)) {
          status = "200";
          text = "OK";
          user = key;
          ++accepted_;
          spdlog::info("zap: accepted worker key {} from {}", key, address);
        } else {
          text = "key not authorised";
          ++rejected_;
          spdlog::warn("zap: rejected CURVE key {} from {}: not in authorized-keys directory {}", key, address,
                       dir_);
        }
      }
    }
    std::vector<zmq::message_t> reply;
    reply.emplace_back(std::string("1.0"));
    reply.emplace_back(request_id);
    reply.emplace_back(status);
    reply.emplace_back(text);
    reply.emplace_back(user);
    reply.emplace_back();
    zmq::send_multipart(rep_, reply);
  }
}

}  // namespace rheo
