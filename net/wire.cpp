#include "net/wire.h"

#include <vector>

#include <zmq_addon.hpp>

#include "common/protocol.h"

namespace rheo::wire {

std::optional<std::variant<Received, Malformed>> receive(zmq::socket_t& socket, bool router) {
  std::vector<zmq::message_t> frames;
  std::optional<std::size_t> n;
  try {
    n = zmq::recv_multipart(socket, std::back_inserter(frames), zmq::recv_flags::dontwait);
  } catch (const zmq::error_t& e) {
    return Malformed{"", std::string("receive failed: ") + e.what()};
  }
  if (!n) return std::nullopt;
  std::size_t k = 0;
  std::string identity;
  if (router) identity = frames[k++].to_string();
  const std::size_t rest = frames.size() - k;
  if (rest < 3 || rest > protocol::kMaxFrames - 1)
    return Malformed{identity, "expected 3 or 4 frames after the identity, got " + std::to_string(rest)};
  if (frames[k].size() != 0) return Malformed{identity, "first frame is not the empty delimiter"};
  ++k;
  Received r;
  r.identity = identity;
  if (router) {
    // Set by the ZAP handler (scheduler/curve_auth.cpp) for a CURVE peer;
    // absent in plain text, where gets() throws. Read from a frame that came
    // off the wire (the identity frame is made by the ROUTER itself).
    try {
      if (const char* user = frames.back().gets("User-Id")) r.peer_key = user;
    } catch (const zmq::error_t&) {
    }
  }
  r.envelope.command = frames[k].to_string();
  if (r.envelope.command.size() > 32) return Malformed{identity, "command frame longer than 32 bytes"};
  ++k;
  r.envelope.body = frames[k].to_string();
  ++k;
  if (k < frames.size()) {
    const auto* p = static_cast<const std::uint8_t*>(frames[k].data());
    r.envelope.blob = Blob(p, p + frames[k].size());
  }
  return r;
}

bool send(zmq::socket_t& socket, const msg::Envelope& e, const std::string* identity) {
  try {
    const auto more = zmq::send_flags::sndmore | zmq::send_flags::dontwait;
    if (identity && !socket.send(zmq::buffer(*identity), more)) return false;
    // After the first frame the rest of a multipart message is atomic.
    if (!socket.send(zmq::message_t(), more)) return false;
    socket.send(zmq::buffer(e.command), more);
    if (e.blob) {
      socket.send(zmq::buffer(e.body), more);
      socket.send(zmq::buffer(*e.blob), zmq::send_flags::dontwait);
    } else {
      socket.send(zmq::buffer(e.body), zmq::send_flags::dontwait);
    }
    return true;
  } catch (const zmq::error_t&) {
    return false;  // EHOSTUNREACH with ZMQ_ROUTER_MANDATORY: the peer is gone
  }
}

std::string printable(const std::string& identity) {
  static const char* hex = "0123456789abcdef";
  std::string s;
  for (unsigned char c : identity) {
    s += hex[c >> 4];
    s += hex[c & 15];
  }
  return s;
}

}  // namespace rheo::wire
