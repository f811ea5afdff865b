// CURVE over real tcp sockets: keygen's files, an authorised worker served,
// an unauthorised one given nothing and named in the scheduler's log.

#include <sys/stat.h>

#include <catch2/catch.hpp>

#include "net/curve_keys.h"
#include "scheduler/keygen.h"
#include "tests/service/service_fixture.h"

using namespace rheo;
using namespace rheo::test;

namespace {
mode_t mode_of(const std::string& path) {
  struct stat st {};
  stat(path.c_str(), &st);
  return st.st_mode & 0777;
}
}  // namespace

TEST_CASE("keygen writes a secret key readable by its owner only and the public key that belongs to it",
          "[service][curve]") {
  TempDir dir;
  const auto p = write_keypair(dir / "sched");
  CHECK(p.secret_file == dir / "sched.key");
  CHECK(mode_of(p.secret_file) == 0600);
  CHECK(mode_of(p.public_file) == 0644);
  const std::string secret = curve::read_key_file(p.secret_file);
  const std::string pub = curve::read_key_file(p.public_file);
  CHECK(secret.size() == 40);
  CHECK(curve::public_from_secret(secret) == pub);  // Curve25519: public = f(secret)
  // A key is never overwritten by accident.
  CHECK_THROWS_WITH(write_keypair(dir / "sched"), Catch::Contains("refusing to overwrite"));
  CHECK(curve::read_key_file(p.public_file) == pub);
}

TEST_CASE("over CURVE an authorised worker gets a job and an unauthorised one gets none, and the log says why",
          "[service][curve]") {
  LogCapture log;
  TempDir dir;
  const auto server = write_keypair(dir / "server");
  const auto good = write_keypair(dir / "good");
  const auto bad = write_keypair(dir / "bad");
  std::filesystem::create_directory(dir / "authorized");
  std::filesystem::copy_file(good.public_file, dir / "authorized/good.pub");

  Store store(dir / "s.db");
  store.submit("s", {small_job(0.8, 0.01)});
  BrokerOptions o;
  o.bind = "tcp://127.0.0.1:*";
  o.curve = CurveServerConfig{server.secret_file, dir / "authorized"};
  BrokerThread broker(dir / "s.db", o);
  const std::string server_pub = curve::read_key_file(server.public_file);

  const std::string bad_secret = curve::read_key_file(bad.secret_file);
  const std::string bad_pub = curve::public_from_secret(bad_secret);
  RawWorker intruder(broker.endpoint(), "intruder", server_pub, bad_pub, bad_secret);
  intruder.hello_ready();
  RawWorker plain(broker.endpoint(), "plain");  // no CURVE at all
  plain.hello_ready();
  CHECK_FALSE(intruder.expect(protocol::kJob, 1500ms));
  CHECK_FALSE(plain.expect(protocol::kJob, 100ms));
  CHECK(log.contains("rejected CURVE key " + bad_pub));
  CHECK(store.queued_count() == 1);

  const std::string good_secret = curve::read_key_file(good.secret_file);
  RawWorker worker(broker.endpoint(), "good", server_pub, curve::public_from_secret(good_secret), good_secret);
  worker.hello_ready();
  auto e = worker.expect(protocol::kJob);
  REQUIRE(e);
  CHECK(store.job(msg::decode_job(msg::parse_body(*e)).ref.job_id)->worker == "good");
  CHECK(log.contains("accepted worker key " + curve::public_from_secret(good_secret)));
}

TEST_CASE("under CURVE a lease is bound to the key that took it: its token does not help another key",
          "[service][curve]") {
  TempDir dir;
  const auto server = write_keypair(dir / "server");
  const auto one = write_keypair(dir / "one");
  const auto two = write_keypair(dir / "two");
  std::filesystem::create_directory(dir / "authorized");
  std::filesystem::copy_file(one.public_file, dir / "authorized/one.pub");
  std::filesystem::copy_file(two.public_file, dir / "authorized/two.pub");
  Store store(dir / "s.db");
  store.submit("s", {small_job(0.8, 0.01)});
  BrokerOptions o;
  o.bind = "tcp://127.0.0.1:*";
  o.curve = CurveServerConfig{server.secret_file, dir / "authorized"};
  BrokerThread broker(dir / "s.db", o);
  const std::string server_pub = curve::read_key_file(server.public_file);
  const auto dial = [&](const std::string& id, const KeygenPaths& k) {
    const std::string secret = curve::read_key_file(k.secret_file);
    return std::make_unique<RawWorker>(broker.endpoint(), id, server_pub, curve::public_from_secret(secret), secret);
  };

  auto holder = dial("one", one);
  holder->hello_ready();
  auto e = holder->expect(protocol::kJob);
  REQUIRE(e);
  const msg::Job job = msg::decode_job(msg::parse_body(*e));
  const double deadline = store.job(job.ref.job_id)->lease_deadline;
  // Another authorised key, even with the lease token (leaked, say), is refused.
  auto other = dial("two", two);
  other->send(msg::encode(msg::Heartbeat{job.ref, Progress{}}));
  auto n = other->expect(protocol::kNack);
  REQUIRE(n);
  CHECK(msg::decode_nack(msg::parse_body(*n)).reason == "lease held by another CURVE key");
  other->send(msg::encode(msg::ResultMsg{job.ref, fake_result_json(small_job(0.8, 0.01)), {}}));
  REQUIRE(other->expect(protocol::kNack));
  CHECK(store.job(job.ref.job_id)->state == JobState::running);
  CHECK(store.job(job.ref.job_id)->lease_deadline == deadline);
  // The same key on a new connection, with the token, reclaims it.
  auto again = dial("one", one);
  again->send(msg::encode(msg::ResultMsg{job.ref, fake_result_json(small_job(0.8, 0.01)), {}}));
  REQUIRE(again->expect(protocol::kAck));
  CHECK(store.job(job.ref.job_id)->state == JobState::done);
}
