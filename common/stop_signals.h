#pragma once
// Stop on SIGTERM or SIGINT, for every long-running command of both binaries
// (`rheosweep-worker --connect`, `rheosweep serve`, `rheosweep run`): the
// handler only sets a flag, which the poll loops read between waits.

#include <atomic>

namespace rheo {

// Installs the handlers (once is enough; again is harmless) and returns the
// flag they set. Async-signal-safe: the handler stores to a lock-free atomic.
const std::atomic<bool>& install_stop_signals();

}  // namespace rheo
