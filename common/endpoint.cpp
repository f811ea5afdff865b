#include "common/endpoint.h"

#include <arpa/inet.h>
#include <net/if.h>
#include <netdb.h>
#include <sys/socket.h>

#include <cctype>

namespace rheo {

namespace {

bool is_address(const std::string& host) {
  unsigned char buf[sizeof(in6_addr)];
  if (host.size() > 2 && host.front() == '[' && host.back() == ']')
    return inet_pton(AF_INET6, host.substr(1, host.size() - 2).c_str(), buf) == 1;
  return inet_pton(AF_INET, host.c_str(), buf) == 1;
}

// 1-65535; 0 too for a bind (any free port, like "*").
bool is_port(const std::string& p, bool bind) {
  if (p.empty() || p.size() > 5) return false;
  for (char c : p)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  const long v = std::stol(p);
  return v >= (bind ? 0 : 1) && v <= 65535;
}

// The first IPv4 address of `host` (else the first IPv6, in brackets), or
// empty with the resolver's reason in `why`.
std::string resolve(const std::string& host, std::string& why) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &res);
  if (rc != 0) {
    why = gai_strerror(rc);
    return {};
  }
  std::string v4, v6;
  for (addrinfo* a = res; a; a = a->ai_next) {
    char text[INET6_ADDRSTRLEN] = {};
    if (a->ai_family == AF_INET && v4.empty())
      inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(a->ai_addr)->sin_addr, text, sizeof text), v4 = text;
    if (a->ai_family == AF_INET6 && v6.empty())
      inet_ntop(AF_INET6, &reinterpret_cast<sockaddr_in6*>(a->ai_addr)->sin6_addr, text, sizeof text),
          v6 = "[" + std::string(text) + "]";
  }
  freeaddrinfo(res);
  if (v4.empty() && v6.empty()) why = "no IPv4 or IPv6 address";
  return v4.empty() ? v6 : v4;
}

}  // namespace

std::string checked_endpoint(const std::string& flag, const std::string& endpoint, EndpointUse use) {
  const std::string head = flag + " " + endpoint + ": ";
  const auto scheme_end = endpoint.find("://");
  if (scheme_end == std::string::npos) {
    const bool path_like = !endpoint.empty() && (endpoint[0] == '/' || endpoint[0] == '.');
    throw EndpointError(head + "no scheme; write " + (path_like ? "ipc://" + endpoint : "tcp://" + endpoint) +
                        " (endpoints are tcp://HOST:PORT or ipc://PATH)");
  }
  const std::string scheme = endpoint.substr(0, scheme_end), rest = endpoint.substr(scheme_end + 3);
  if (scheme == "ipc" || scheme == "inproc") {
    if (rest.empty()) throw EndpointError(head + "empty " + scheme + " path");
    return endpoint;
  }
  if (scheme != "tcp")
    throw EndpointError(head + "unknown scheme '" + scheme + "'; endpoints are tcp://HOST:PORT or ipc://PATH");
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw EndpointError(head + "a tcp endpoint is tcp://HOST:PORT, e.g. tcp://127.0.0.1:27556");
  const std::string host = rest.substr(0, colon), port = rest.substr(colon + 1);
  const bool bind = use == EndpointUse::bind;
  if (!(is_port(port, bind) || (bind && port == "*")))
    throw EndpointError(head + "port must be " + (bind ? "0-65535 or * (any free port)" : "1-65535") + " (got '" +
                        port + "')");
  if (is_address(host) || (use == EndpointUse::bind && host == "*")) return endpoint;
  std::string why;
  const std::string address = resolve(host, why);
  if (address.empty()) {
    // ZeroMQ binds to an interface by name, too (tcp://eth0:PORT).
    if (use == EndpointUse::bind && if_nametoindex(host.c_str()) != 0) return endpoint;
    throw EndpointError(head + "host '" + host + "' does not resolve (" + why + "); give an address, e.g. tcp://" +
                        "127.0.0.1:" + port);
  }
  return use == EndpointUse::bind ? "tcp://" + address + ":" + port : endpoint;
}

}  // namespace rheo
