#pragma once
// Envelopes on ZeroMQ sockets (common/protocol.h gives the frame layout):
//   DEALER side: [""] [command] [json] [blob?]
//   ROUTER side: [identity] [""] [command] [json] [blob?]
// Framing errors come back as a reason, never as an exception, so that a
// peer's garbage cannot unwind a poll loop.

#include <optional>
#include <string>
#include <variant>

#include <zmq.hpp>

#include "common/messages.h"

namespace rheo::wire {

struct Received {
  std::string identity;  // ROUTER side only
  std::string peer_key;  // ROUTER side under CURVE: the peer's public key (Z85, the ZAP User-Id); else ""
  msg::Envelope envelope;
};

// A message that could not even be framed: why, and who sent it.
struct Malformed {
  std::string identity;
  std::string reason;
};

// Receives one whole multipart message without blocking (call after poll).
// None when nothing is waiting.
std::optional<std::variant<Received, Malformed>> receive(zmq::socket_t& socket, bool router);

// Sends without blocking; false when the peer is unreachable or its queue is
// full (the caller decides what that means).
bool send(zmq::socket_t& socket, const msg::Envelope& e, const std::string* identity = nullptr);

// Printable form of a routing identity (hex) for log lines.
std::string printable(const std::string& identity);

}  // namespace rheo::wire
