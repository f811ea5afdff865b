// Protocol messages: every struct survives encode -> decode unchanged, and
// the C++ validator accepts tests/data/messages/good/ and rejects
// tests/data/messages/bad/ (the schema check, message_schema.py, runs on the
// same corpus, so the two agree).

#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

#include "common/messages.h"
#include "common/protocol.h"
#include "common/result_json.h"

using namespace rheo;
using namespace rheo::msg;
using nlohmann::json;

namespace {
Envelope corpus_envelope(const std::filesystem::path& p) {
  std::ifstream in(p);
  const json j = json::parse(in);
  Envelope e{j.at("command").get<std::string>(), j.at("body").dump(), std::nullopt};
  if (j.value("blob", false)) e.blob = Blob{1, 2, 3};
  return e;
}
std::vector<std::filesystem::path> corpus(const char* verdict) {
  std::vector<std::filesystem::path> files;
  for (const auto& f : std::filesystem::directory_iterator(std::string(RHEO_SOURCE_DIR) + "/tests/data/messages/" + verdict))
    if (f.path().extension() == ".json") files.push_back(f.path());
  std::sort(files.begin(), files.end());
  return files;
}
}  // namespace

TEST_CASE("each message decodes to what was encoded", "[messages]") {
  const JobRef ref{"abc123", 4, {}};
  Progress p{Phase::measuring, 1.5, 5.0, 3000, 0.025, 2.0e6};

  auto hb = decode_heartbeat(parse_body(encode(Heartbeat{ref, p})));
  REQUIRE(hb.job);
  CHECK(hb.job->job_id == "abc123");
  CHECK(hb.job->attempt == 4);
  REQUIRE(hb.progress);
  CHECK(hb.progress->phase == Phase::measuring);
  CHECK(hb.progress->strain == 1.5);
  CHECK(hb.progress->rel_error == 0.025);
  CHECK(hb.progress->steps == 3000);
  CHECK_FALSE(decode_heartbeat(parse_body(encode(Heartbeat{}))).job);

  const auto h = decode_hello(parse_body(encode(Hello{"w-1", protocol::kVersion, 8, "node"})));
  CHECK(h.worker_id == "w-1");
  CHECK(h.cores == 8);

  Job job;
  job.ref = ref;
  job.ref.token = new_lease_token();
  job.spec.phi = 0.8;
  job.spec.rate = 1e-3;
  job.spec.n = 64;
  job.lease_s = 12;
  const Blob blob = {0, 255, 7};
  const Envelope je = encode(job, &blob);
  REQUIRE(je.blob);
  CHECK(*je.blob == blob);  // the checkpoint is a frame of its own, bytes as they are
  CHECK(je.body.find("\"has_checkpoint\":true") != std::string::npos);
  const Job back = decode_job(parse_body(je));
  CHECK(back.spec.phi == 0.8);
  CHECK(back.spec.n == 64);
  CHECK(back.has_checkpoint);
  CHECK(back.lease_s == 12);
  CHECK(back.ref.token == job.ref.token);

  const auto cp = decode_checkpoint(parse_body(encode(Checkpoint{ref, p}, blob)));
  CHECK(cp.progress.strain_target == 5.0);
  const auto a = decode_ack(parse_body(encode(Ack{ref, "result"})));
  CHECK(a.of == "result");
  const auto n = decode_nack(parse_body(encode(Nack{ref, "checkpoint", "stale", {}})));
  CHECK(n.reason == "stale");
  CHECK(decode_failed(parse_body(encode(Failed{ref, "boom"}))).reason == "boom");
  CHECK(decode_released(parse_body(encode(Released{ref}))).ref.attempt == 4);
  CHECK(decode_cancel(parse_body(encode(Cancel{ref, "user"}))).reason == "user");
}

TEST_CASE("the lease token travels with the job and in the worker's messages, never back", "[messages]") {
  const std::string token = new_lease_token();
  CHECK(token.size() == 32);
  CHECK(token.find_first_not_of("0123456789abcdef") == std::string::npos);
  CHECK(new_lease_token() != token);  // 128 random bits: equal only by a bug
  const JobRef ref{"abc123", 4, token};
  for (const Envelope& e : {encode(Heartbeat{ref, Progress{}}), encode(Checkpoint{ref, Progress{}}, Blob{1}),
                            encode(Failed{ref, "boom"}), encode(Released{ref})})
    CHECK(parse_body(e).at("lease_token") == token);
  // The scheduler's answers name the job only.
  for (const Envelope& e : {encode(Ack{ref, "result"}), encode(Nack{ref, "result", "no", {}}), encode(Cancel{ref, "x"})})
    CHECK_FALSE(parse_body(e).contains("lease_token"));
  // A nack need not name a job; the answer to hello names the versions.
  const Nack v = decode_nack(parse_body(encode(Nack{{}, "hello", "hello.version: ...", {1}})));
  CHECK(v.ref.job_id.empty());
  CHECK(v.versions == std::vector<int>{1});
  // What a job message names, read from a body that does not decode.
  const auto named = job_ref_of(nlohmann::json::parse(R"({"job_id":"j","attempt":3,"result":7})"));
  REQUIRE(named);
  CHECK(named->attempt == 3);
  CHECK_FALSE(job_ref_of(nlohmann::json::parse(R"({"job_id":"j","attempt":0})")));
  CHECK_FALSE(job_ref_of(nlohmann::json::parse(R"({"attempt":3})")));
}

TEST_CASE("a bad message is refused with one line naming the field", "[messages]") {
  auto reason = [](const std::string& command, const std::string& body) {
    try {
      validate(Envelope{command, body, std::nullopt});
    } catch (const MessageError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK(reason("heartbeat", R"({"job_id":"j","attempt":0})") ==
        "heartbeat.attempt: must be an integer in [1, 1000000] (got 0)");
  CHECK(reason("hello", R"({"worker_id":"w","version":1,"cores":2,"gpu":1})") == "hello.gpu: unknown key (got 1)");
  CHECK(reason("ready", "[1,2]") == "ready: body must be a JSON object");
  // What reaches a log line or the store's worker column is printable.
  CHECK(reason("hello", R"({"worker_id":"a\nb","version":1,"cores":1})") ==
        R"(hello.worker_id: must be printable ASCII (0x20 to 0x7e) (got "a\nb"))");
  CHECK(reason("hello", R"({"worker_id":"a","version":1,"cores":1,"host":"\u001b[2J"})")
            .rfind("hello.host: must be printable ASCII", 0) == 0);
  CHECK(reason("bogus", "{}") == "unknown command \"bogus\"");
  // Nesting is bounded before parsing: the parser recurses per level, and a
  // megabyte of '[' would otherwise overflow the stack.
  CHECK(reason("hello", "{\"worker_id\":" + std::string(200000, '[') + std::string(200000, ']') + "}") ==
        "hello: body nested deeper than 64 levels");
  CHECK(reason("job", R"({"job_id":"j","attempt":1,"lease_token":"0123456789abcdef0123456789abcdef",)"
                      R"("spec":{"phi":2,"rate":0},"lease_s":1})")
            .rfind("job.spec: job.phi:", 0) == 0);
}

TEST_CASE("the validator accepts the good corpus and rejects the bad one", "[messages]") {
  const auto good = corpus("good"), bad = corpus("bad");
  REQUIRE(good.size() >= 10);
  REQUIRE(bad.size() >= 10);
  for (const auto& f : good) {
    INFO(f.filename().string());
    CHECK_NOTHROW(validate(corpus_envelope(f)));
  }
  for (const auto& f : bad) {
    INFO(f.filename().string());
    CHECK_THROWS_AS(validate(corpus_envelope(f)), MessageError);
  }
}
