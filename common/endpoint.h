#pragma once
// Endpoints as users type them (`serve --bind`, `rheosweep-worker --connect`),
// checked before ZeroMQ sees them so that a typo gets a one-line reason
// instead of errno text ("No such device"):
//   - no scheme ("127.0.0.1:27556") is named as the problem, with the fix;
//   - a tcp host name is resolved: for a bind it is replaced by its address
//     (ZeroMQ binds to addresses and interface names only); for a connect it
//     is kept (ZeroMQ resolves it again on every reconnect) once it resolves;
//   - a name that does not resolve says to give an address.
// Accepted: tcp://HOST:PORT (HOST an address, a name, an interface or "*";
// PORT 1-65535, or 0 or "*" for a bind: any free port), ipc://PATH,
// inproc://NAME.

#include <stdexcept>
#include <string>

namespace rheo {

struct EndpointError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

enum class EndpointUse { bind, connect };

// `flag` names the option in messages ("--bind"). Returns the endpoint to hand
// to ZeroMQ; throws EndpointError with one line naming the flag and the fix.
std::string checked_endpoint(const std::string& flag, const std::string& endpoint, EndpointUse use);

}  // namespace rheo
