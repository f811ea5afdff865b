// The broker over real sockets and a real SQLite file: what it stores before
// it acknowledges, what it refuses, and that garbage never stops it.

#include <catch2/catch.hpp>

#include "tests/service/service_fixture.h"

using namespace rheo;
using namespace rheo::test;
using nlohmann::json;

namespace {

BrokerOptions local_options(const TempDir& dir, double lease_s = 30.0) {
  BrokerOptions o;
  o.bind = "ipc://" + dir / "broker.ipc";
  o.policy.lease_s = lease_s;
  o.policy.expiry_sweep_interval = 100ms;
  return o;
}

msg::Job decode_job(const msg::Envelope& e) { return msg::decode_job(msg::parse_body(e)); }

std::int64_t count_events(const Store& s, const std::string& job_id, const std::string& kind) {
  std::int64_t n = 0;
  for (const auto& e : s.events(0, 100000))
    if (e.job_id == job_id && e.kind == kind) ++n;
  return n;
}

}  // namespace

TEST_CASE("a checkpoint is stored before its ack and a result is committed before its ack", "[service][broker]") {
  TempDir dir;
  Store store(dir / "s.db");
  store.submit("s", {small_job(0.8, 0.01)});
  BrokerThread broker(dir / "s.db", local_options(dir));
  RawWorker w(broker.endpoint());
  w.hello_ready();

  auto e = w.expect(protocol::kJob);
  REQUIRE(e);
  const msg::Job job = decode_job(*e);
  CHECK(job.ref.attempt == 1);
  CHECK_FALSE(job.has_checkpoint);
  CHECK(job.spec.n == 64);

  const Blob blob = test_checkpoint(small_job(0.8, 0.01), 5);
  w.send(msg::encode(msg::Checkpoint{job.ref, Progress{Phase::transient, 0.02, 0.05, 5, std::nullopt, 0}}, blob));
  auto ack = w.expect(protocol::kAck);
  REQUIRE(ack);
  CHECK(msg::decode_ack(msg::parse_body(*ack)).of == "checkpoint");
  // The ack came after the commit: another connection sees the blob now.
  const auto cp = store.checkpoint(job.ref.job_id);
  REQUIRE(cp);
  CHECK(cp->blob == blob);
  CHECK(cp->attempt == 1);

  const json result = fake_result_json(small_job(0.8, 0.01));
  w.send(msg::encode(msg::ResultMsg{job.ref, result, {}}));
  ack = w.expect(protocol::kAck);
  REQUIRE(ack);
  CHECK(msg::decode_ack(msg::parse_body(*ack)).of == "result");
  CHECK(store.job(job.ref.job_id)->state == JobState::done);
  REQUIRE(store.result_json(job.ref.job_id));

  // Delivered again (the ack was lost, say): acked again, stored once.
  w.send(msg::encode(msg::ResultMsg{job.ref, result, {}}));
  REQUIRE(w.expect(protocol::kAck));
  CHECK(count_events(store, job.ref.job_id, "complete") == 1);
}

TEST_CASE("messages from a stale attempt are refused and change nothing", "[service][broker]") {
  TempDir dir;
  Store store(dir / "s.db");
  store.submit("s", {small_job(0.8, 0.01)});
  // Lease 0.5 s: the first worker's lease runs out while it stays silent.
  BrokerThread broker(dir / "s.db", local_options(dir, 0.5));
  RawWorker first(broker.endpoint(), "first");
  first.hello_ready();
  auto e = first.expect(protocol::kJob);
  REQUIRE(e);
  const msg::Job old = decode_job(*e);
  const Blob nine = test_checkpoint(small_job(0.8, 0.01), 9);
  first.send(msg::encode(msg::Checkpoint{old.ref, Progress{Phase::transient, 0.01, 0.05, 2, std::nullopt, 0}}, nine));
  REQUIRE(first.expect(protocol::kAck));

  RawWorker second(broker.endpoint(), "second");
  second.hello_ready();
  e = second.expect(protocol::kJob, 5000ms);
  REQUIRE(e);
  const msg::Job fresh = decode_job(*e);
  CHECK(fresh.ref.job_id == old.ref.job_id);
  CHECK(fresh.ref.attempt == old.ref.attempt + 1);
  // The re-leased job resumes from the latest checkpoint, sent as a blob frame.
  CHECK(fresh.has_checkpoint);
  REQUIRE(e->blob);
  CHECK(*e->blob == nine);

  // The old attempt speaks up: heartbeat, checkpoint and result all refused.
  first.send(msg::encode(msg::Heartbeat{old.ref, Progress{}}));
  auto n = first.expect(protocol::kNack);
  REQUIRE(n);
  CHECK(msg::decode_nack(msg::parse_body(*n)).of == "heartbeat");
  first.send(msg::encode(msg::Checkpoint{old.ref, Progress{}}, test_checkpoint(small_job(0.8, 0.01), 6)));
  REQUIRE(first.expect(protocol::kNack));
  first.send(msg::encode(msg::ResultMsg{old.ref, fake_result_json(small_job(0.8, 0.01)), {}}));
  n = first.expect(protocol::kNack);
  REQUIRE(n);
  CHECK(msg::decode_nack(msg::parse_body(*n)).of == "result");

  const auto row = store.job(old.ref.job_id);
  CHECK(row->state == JobState::running);
  CHECK(row->attempt == fresh.ref.attempt);
  CHECK_FALSE(store.result_json(old.ref.job_id));
  CHECK(store.checkpoint(old.ref.job_id)->blob == nine);
}

TEST_CASE("garbage, invalid and oversized messages are dropped with a log line, the broker keeps serving",
          "[service][broker]") {
  LogCapture log;
  TempDir dir;
  Store store(dir / "s.db");
  store.submit("s", {small_job(0.8, 0.01)});
  BrokerOptions o = local_options(dir);
  o.max_frame_bytes = 16 << 20;  // 16 MiB (> kMaxJsonBytes), so the test need not allocate 256 MiB
  BrokerThread broker(dir / "s.db", o);

  {
    RawWorker bad(broker.endpoint(), "bad");
    auto& s = bad.socket();
    s.send(zmq::buffer(std::string("garbage")));                              // one frame, no delimiter
    s.send(zmq::buffer(std::string("x")), zmq::send_flags::sndmore);          // non-empty delimiter
    s.send(zmq::buffer(std::string("hello")), zmq::send_flags::sndmore);
    s.send(zmq::buffer(std::string("{}")));
    bad.send(msg::Envelope{"launch-missiles", "{}", std::nullopt});          // unknown command
    bad.send(msg::Envelope{"hello", "{not json", std::nullopt});              // not JSON
    bad.send(msg::Envelope{"hello", R"({"worker_id":"x","version":1,"cores":0})", std::nullopt});  // out of range
    bad.send(msg::Envelope{"checkpoint", R"({"job_id":"j","attempt":1,"progress":{"phase":"x","strain":0}})",
                           Blob{1}});                                    // bad phase
    bad.send(msg::Envelope{"checkpoint", R"({"job_id":"j","attempt":1})", std::nullopt});  // blob missing
    bad.send(msg::Envelope{"ready", std::string(protocol::kMaxJsonBytes + 1, ' '), std::nullopt});  // body too big
    bad.send(msg::Envelope{"hello", std::string(1 << 20, '['), std::nullopt});  // would overflow a recursive parser
    // The last two carry 9 MB: on a busy machine they take longer than a
    // fixed pause to arrive; wait for the last one's log line (at most 10 s).
    for (int i = 0; i < 100 && !log.contains("body nested deeper than 64 levels"); ++i)
      std::this_thread::sleep_for(100ms);
  }
  CHECK(log.contains("dropped message from"));
  CHECK(log.contains("unknown command \"launch-missiles\""));
  CHECK(log.contains("body is not valid JSON"));
  CHECK(log.contains("hello.cores: must be an integer in [1, 65536] (got 0)"));
  CHECK(log.contains("checkpoint.progress.phase"));
  CHECK(log.contains("checkpoint: blob frame missing"));
  CHECK(log.contains("exceeds"));
  CHECK(log.contains("body nested deeper than 64 levels"));

  {
    // A frame above ZMQ_MAXMSGSIZE: libzmq drops the connection.
    RawWorker huge(broker.endpoint(), "huge");
    huge.send(msg::encode(msg::Hello{"huge", protocol::kVersion, 1, "test"}));
    huge.send(msg::Envelope{"checkpoint", R"({"job_id":"j","attempt":1,"progress":{"phase":"transient","strain":0}})",
                            Blob(17 << 20, 7)});
    std::this_thread::sleep_for(300ms);
  }

  // Nothing changed, and an honest worker is still served.
  CHECK(store.queued_count() == 1);
  RawWorker good(broker.endpoint(), "good");
  good.hello_ready();
  auto e = good.expect(protocol::kJob);
  REQUIRE(e);
  const auto job = decode_job(*e);
  CHECK(store.job(job.ref.job_id)->worker == "good");
}

TEST_CASE("a non-loopback tcp bind without CURVE is refused with a one-line reason", "[service][broker]") {
  TempDir dir;
  Store store(dir / "s.db");
  zmq::context_t ctx;
  BrokerOptions o;
  o.bind = "tcp://0.0.0.0:0";
  try {
    Broker b(store, ctx, o);
    FAIL("bound without CURVE");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    CHECK(what.find("requires CURVE") != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }
  CHECK(endpoint_is_local("tcp://127.0.0.1:5555"));
  CHECK(endpoint_is_local("tcp://localhost:5555"));
  CHECK(endpoint_is_local("tcp://[::1]:5555"));
  CHECK(endpoint_is_local("ipc:///tmp/x.ipc"));
  CHECK_FALSE(endpoint_is_local("tcp://*:5555"));
  CHECK_FALSE(endpoint_is_local("tcp://10.1.2.3:5555"));
  CHECK_FALSE(endpoint_is_local("tcp://eth0:5555"));
}

TEST_CASE("a job submitted by another process while the broker runs is handed out within a second",
          "[service][broker]") {
  TempDir dir;
  { Store init(dir / "s.db"); }
  BrokerThread broker(dir / "s.db", local_options(dir));
  RawWorker w(broker.endpoint());
  w.hello_ready();
  CHECK_FALSE(w.expect(protocol::kJob, 400ms));  // nothing queued yet
  Store other(dir / "s.db");
  other.submit("late", {small_job(0.79, 0.001)});
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(w.expect(protocol::kJob, 2000ms));
  CHECK(std::chrono::steady_clock::now() - t0 < 1000ms);
}

TEST_CASE("an unstable job with numerics.retry_halve_dt is retried once with dt halved, and the result says so",
          "[service][broker]") {
  TempDir dir;
  Store store(dir / "s.db");
  json spec = small_job(0.8, 0.01);
  spec["numerics"] = {{"retry_halve_dt", true}, {"dt", 0.04}};
  store.submit("s", {spec});
  BrokerThread broker(dir / "s.db", local_options(dir));
  RawWorker w(broker.endpoint());
  w.hello_ready();
  auto e = w.expect(protocol::kJob);
  REQUIRE(e);
  auto job = decode_job(*e);
  CHECK(job.spec.numerics.dt == 0.04);
  // The runner hands over its last good state before reporting the blow-up.
  w.send(msg::encode(msg::Checkpoint{job.ref, Progress{Phase::transient, 0.01, 0.05, 2, std::nullopt, 0}},
                     test_checkpoint(spec, 4)));
  REQUIRE(w.expect(protocol::kAck));
  w.send(msg::encode(msg::ResultMsg{job.ref, fake_result_json(spec, Status::unstable), {}}));
  REQUIRE(w.expect(protocol::kAck));
  w.send(msg::encode(msg::Ready{}));
  e = w.expect(protocol::kJob);
  REQUIRE(e);
  auto retry = decode_job(*e);
  CHECK(retry.ref.attempt == job.ref.attempt + 1);
  CHECK(retry.spec.numerics.dt == 0.02);  // halved, exactly
  CHECK(retry.note.find("dt halved") != std::string::npos);
  // It resumes from that last good state, which the runner continues at the
  // halved dt (lease_policy.h).
  CHECK(retry.has_checkpoint);
  CHECK(count_events(store, job.ref.job_id, kRetryEvent) == 1);

  // Unstable again: no second retry; the job fails, and the result records the retry.
  json again = fake_result_json(spec, Status::unstable);
  again["job"]["numerics"]["dt"] = 0.02;
  w.send(msg::encode(msg::ResultMsg{retry.ref, again, {}}));
  REQUIRE(w.expect(protocol::kAck));
  CHECK(store.job(job.ref.job_id)->state == JobState::failed);
  const json stored = json::parse(*store.result_json(job.ref.job_id));
  CHECK(stored["notes"]["retry"].get<std::string>().find("dt halved from the checkpoint at strain 0.01") !=
        std::string::npos);
}
