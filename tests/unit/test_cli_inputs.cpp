// What a user types, checked before any work: misspelt words get the closest
// known one (common/suggest.h), endpoints get a one-line reason naming the
// problem and the fix (common/endpoint.h).
#include <catch2/catch.hpp>

#include "common/endpoint.h"
#include "common/suggest.h"

using namespace rheo;

TEST_CASE("suggest: edit distance counts one per insertion, deletion, substitution, swap", "[cli]") {
  CHECK(edit_distance("status", "status") == 0);
  CHECK(edit_distance("stauts", "status") == 1);  // a swap of neighbours
  CHECK(edit_distance("--rates", "--rate") == 1);
  CHECK(edit_distance("sumbit", "submit") == 1);
  CHECK(edit_distance("", "abc") == 3);
  CHECK(edit_distance("kitten", "sitting") == 3);
}

TEST_CASE("suggest: the closest candidate only when it is close enough to be a typo", "[cli]") {
  const std::vector<std::string> cmds = {"submit", "status", "results", "resume", "cancel", "extend", "serve", "run"};
  CHECK(closest_match("stauts", cmds) == "status");
  CHECK(closest_match("reslts", cmds) == "results");
  CHECK(closest_match("rn", cmds) == "run");
  CHECK(closest_match("frobnicate", cmds).empty());
  const std::vector<std::string> opts = {"--db", "--sweep", "--phi", "--rate", "--state", "--format"};
  CHECK(closest_match("--rates", opts) == "--rate");
  CHECK(closest_match("--swep", opts) == "--sweep");
  CHECK(closest_match("--verbose", opts).empty());
}

TEST_CASE("endpoint: a missing scheme is named, with the endpoint written out", "[cli]") {
  CHECK_THROWS_WITH(checked_endpoint("--bind", "127.0.0.1:27556", EndpointUse::bind),
                    "--bind 127.0.0.1:27556: no scheme; write tcp://127.0.0.1:27556 (endpoints are tcp://HOST:PORT or "
                    "ipc://PATH)");
  CHECK_THROWS_WITH(checked_endpoint("--connect", "/tmp/s.ipc", EndpointUse::connect),
                    Catch::StartsWith("--connect /tmp/s.ipc: no scheme; write ipc:///tmp/s.ipc"));
  CHECK_THROWS_WITH(checked_endpoint("--bind", "udp://1.2.3.4:5", EndpointUse::bind),
                    Catch::Contains("unknown scheme 'udp'"));
  CHECK_THROWS_WITH(checked_endpoint("--bind", "tcp://127.0.0.1", EndpointUse::bind),
                    Catch::Contains("a tcp endpoint is tcp://HOST:PORT"));
  CHECK_THROWS_WITH(checked_endpoint("--connect", "tcp://127.0.0.1:70000", EndpointUse::connect),
                    Catch::Contains("port must be 1-65535 (got '70000')"));
  CHECK_THROWS_WITH(checked_endpoint("--connect", "tcp://127.0.0.1:*", EndpointUse::connect),
                    Catch::Contains("port must be 1-65535"));
  CHECK_THROWS_WITH(checked_endpoint("--bind", "tcp://127.0.0.1:x", EndpointUse::bind),
                    Catch::Contains("port must be 0-65535 or * (any free port) (got 'x')"));
}

TEST_CASE("endpoint: addresses pass, host names resolve (to an address for a bind)", "[cli]") {
  CHECK(checked_endpoint("--bind", "tcp://127.0.0.1:27556", EndpointUse::bind) == "tcp://127.0.0.1:27556");
  CHECK(checked_endpoint("--bind", "tcp://*:*", EndpointUse::bind) == "tcp://*:*");
  CHECK(checked_endpoint("--bind", "tcp://0.0.0.0:0", EndpointUse::bind) == "tcp://0.0.0.0:0");  // any free port
  CHECK(checked_endpoint("--bind", "tcp://[::1]:5", EndpointUse::bind) == "tcp://[::1]:5");
  CHECK(checked_endpoint("--bind", "ipc:///tmp/x.ipc", EndpointUse::bind) == "ipc:///tmp/x.ipc");
  // localhost is in /etc/hosts on every machine this runs on.
  const std::string b = checked_endpoint("--bind", "tcp://localhost:27556", EndpointUse::bind);
  CHECK((b == "tcp://127.0.0.1:27556" || b == "tcp://[::1]:27556"));
  CHECK(checked_endpoint("--connect", "tcp://localhost:27556", EndpointUse::connect) == "tcp://localhost:27556");
  // A name under .invalid never resolves (RFC 6761).
  CHECK_THROWS_WITH(checked_endpoint("--connect", "tcp://no-such-host.invalid:27556", EndpointUse::connect),
                    Catch::StartsWith("--connect tcp://no-such-host.invalid:27556: host 'no-such-host.invalid' does "
                                      "not resolve") &&
                        Catch::EndsWith("give an address, e.g. tcp://127.0.0.1:27556"));
}
