#include "scheduler/serve.h"

#include <iostream>
#include <optional>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <zmq.hpp>

#include "common/endpoint.h"
#include "common/stop_signals.h"
#include "net/curve_keys.h"
#include "scheduler/broker.h"
#include "scheduler/store.h"
#include "scheduler/store_commands.h"

namespace rheo {

int serve_command(const ServeOptions& o) {
  if (!(o.lease_s >= 2.0 && o.lease_s <= 86400.0)) {
    std::cerr << "--lease: must be in [2, 86400] seconds, at least two heartbeats (got " << o.lease_s << ")\n";
    return 2;
  }
  BrokerOptions b;
  b.policy.lease_s = o.lease_s;
  if (!o.curve_secret.empty() || !o.authorized_keys.empty())
    b.curve = CurveServerConfig{o.curve_secret, o.authorized_keys};
  try {
    check_db_location(o.db);
    b.bind = checked_endpoint("--bind", o.bind, EndpointUse::bind);
    check_bind_security(b.bind, b.curve ? &*b.curve : nullptr);
    // Checked before the store is opened: a refused start writes nothing.
    if (b.curve) curve::read_key_file(b.curve->secret_key_file);
  } catch (const std::invalid_argument& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const curve::KeyError& e) {
    std::cerr << "--curve-secret: " << e.what() << "\n";
    return 2;
  }
  const auto& stop = install_stop_signals();
  spdlog::set_default_logger(
      std::make_shared<spdlog::logger>("serve", std::make_shared<spdlog::sinks::stderr_color_sink_mt>()));
  try {
    Store store(o.db);
    zmq::context_t ctx;
    Broker broker(store, ctx, b);
    spdlog::info("serve: store {} ({} queued)", o.db, store.queued_count());
    if (b.bind != o.bind) spdlog::info("serve: --bind {} is {}", o.bind, b.bind);
    broker.run(stop);
    const auto& c = broker.counters();
    spdlog::info("serve: stopping on signal; dispatched {}, results {}, checkpoints {}, expired {}, dropped {}",
                 c.dispatched, c.results_stored, c.checkpoints_stored, c.expired, c.dropped);
    return 0;
  } catch (const curve::KeyError& e) {
    std::cerr << "--curve-secret: " << e.what() << "\n";
    return 2;
  } catch (const zmq::error_t& e) {
    std::cerr << "--bind " << o.bind << ": " << e.what() << "\n";
    return 1;
  } catch (const StoreError& e) {
    std::cerr << "--db " << o.db << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace rheo
