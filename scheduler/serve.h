#pragma once
// `rheosweep serve --db FILE --bind ENDPOINT [--lease S]`: the scheduler as a
// daemon. Opens (or creates) the store, binds the broker, serves until
// SIGINT or SIGTERM, then exits 0. Leases held by workers stay in the file:
// a restarted scheduler honours them until they expire (docs/protocol.md).

#include <string>

namespace rheo {

struct ServeOptions {
  std::string db = "rheosweep.db";
  std::string bind = "tcp://127.0.0.1:5555";
  double lease_s = 30.0;
  std::string curve_secret;     // --curve-secret FILE (PREFIX.key)
  std::string authorized_keys;  // --authorized-keys DIR (workers' PREFIX.pub files)
};

// Returns the exit code: 0 after a signal, 2 with a one-line reason on bad
// options (logged to stderr), 1 when the store or the socket fails.
int serve_command(const ServeOptions& options);

}  // namespace rheo
