// Job identity (docs/store.md "Canonical form"): the same job spelled
// differently is one job; a different job is another; a parameter added
// later with its default leaves every existing id alone.
#include <catch2/catch.hpp>

#include "common/job_json.h"
#include "scheduler/job_identity.h"

using nlohmann::json;
using namespace rheo;

TEST_CASE("sha256_hex matches the FIPS 180-2 test vector", "[identity]") {
  // SHA-256("abc"), FIPS 180-2 appendix B.1.
  CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST_CASE("a job of phi and rate alone has the canonical form {numerics.skin, phi, rate}", "[identity]") {
  const JobIdentity id = job_identity(json{{"phi", 0.8}, {"rate", 1e-4}});
  // The default skin changed from 0.2 (frozen as the introduction default) to
  // "auto", so a job that states nothing differs from the jobs stored before
  // that change, and its canonical form says so.
  CHECK(id.canonical == R"({"numerics":{"skin":"auto"},"phi":0.8,"rate":0.0001})");
  CHECK(id.id == sha256_hex(id.canonical));
  CHECK(id.id.size() == 64);
  // The full form is what the worker runs: every default filled in.
  CHECK(id.full.at("n") == 10000);
  CHECK(id.full.at("run").at("rel_error") == 0.02);
}

TEST_CASE("defaults written out or omitted give the same id", "[identity]") {
  const json terse = {{"phi", 0.78}, {"rate", 1e-5}, {"model", {{"mu", 0.5}}}};
  json explicit_ = job_to_json(job_from_json(terse));  // every key, default values spelled out
  CHECK(job_identity(terse).id == job_identity(explicit_).id);
  // Some defaults only, as a user might write them.
  const json partial = {{"phi", 0.78}, {"rate", 1e-5}, {"n", 10000}, {"seed", 1},
                        {"model", {{"mu", 0.5}, {"kt", 0.5}}}, {"run", {{"rel_error", 0.02}}}};
  CHECK(job_identity(partial).id == job_identity(terse).id);
}

TEST_CASE("key order and number spelling do not change the id", "[identity]") {
  const json a = json::parse(R"({"phi": 0.78, "rate": 1e-5, "model": {"mu": 0.5, "zeta": 0.2}})");
  const json b = json::parse(R"({"model": {"zeta": 0.2, "mu": 0.5}, "rate": 0.00001, "phi": 0.780})");
  CHECK(job_identity(a).id == job_identity(b).id);
  // rate 1 as an integer and as a real are the same job.
  CHECK(job_identity(json{{"phi", 0.8}, {"rate", 1}}).id == job_identity(json{{"phi", 0.8}, {"rate", 1.0}}).id);
}

TEST_CASE("different physics or numerics give different ids", "[identity]") {
  const std::string base = job_identity(json{{"phi", 0.78}, {"rate", 1e-5}}).id;
  CHECK(job_identity(json{{"phi", 0.79}, {"rate", 1e-5}}).id != base);
  CHECK(job_identity(json{{"phi", 0.78}, {"rate", 1e-4}}).id != base);
  CHECK(job_identity(json{{"phi", 0.78}, {"rate", 1e-5}, {"seed", 2}}).id != base);
  CHECK(job_identity(json{{"phi", 0.78}, {"rate", 1e-5}, {"run", {{"rel_error", 0.01}}}}).id != base);
  CHECK(job_identity(json{{"phi", 0.78}, {"rate", 1e-5}, {"observables", {"flow"}}}).id != base);
  // An empty observable list (integrate only) is not the default list.
  CHECK(job_identity(json{{"phi", 0.78}, {"rate", 1e-5}, {"observables", json::array()}}).id != base);
}

TEST_CASE("a parameter added later with its default leaves existing ids alone", "[identity]") {
  // Play the future: the job gains numerics.new_param (default 7). A job of
  // today, run by that future binary, has new_param = 7 in its full form.
  const json today = job_to_json(job_from_json(json{{"phi", 0.78}, {"rate", 1e-5}, {"model", {{"mu", 0.3}}}}));
  json future = today;
  future["numerics"]["new_param"] = 7;
  json future_defaults = introduction_defaults();
  future_defaults["numerics"]["new_param"] = 7;
  CHECK(strip_defaults(future, future_defaults).dump() == strip_introduction_defaults(today).dump());
  // A job that sets the new parameter to something else is a new job.
  future["numerics"]["new_param"] = 8;
  CHECK(strip_defaults(future, future_defaults).dump() != strip_introduction_defaults(today).dump());
}

TEST_CASE("every key of the job has a frozen default of introduction", "[identity]") {
  // A key added to JobSpec without an entry in introduction_defaults() would
  // never be stripped: its default value would change every job's id.
  const json full = job_to_json(job_from_json(json{{"phi", 0.5}, {"rate", 0.0}}));
  const json& d = introduction_defaults();
  for (auto it = full.begin(); it != full.end(); ++it) {
    if (it.key() == "phi" || it.key() == "rate") continue;
    INFO(it.key());
    REQUIRE(d.contains(it.key()));
    if (it.value().is_object())
      for (auto sub = it.value().begin(); sub != it.value().end(); ++sub) {
        INFO(it.key() + "." + sub.key());
        CHECK(d.at(it.key()).contains(sub.key()));
      }
  }
}

TEST_CASE("an invalid spec has no identity: JobError names the field", "[identity]") {
  CHECK_THROWS_WITH(job_identity(json{{"phi", 1.2}, {"rate", 1e-5}}), Catch::Contains("job.phi"));
  CHECK_THROWS_WITH(job_identity(json{{"phi", 0.8}}), Catch::Contains("job.rate: required"));
}

TEST_CASE("run.particle_steps_max, added later, leaves the ids of jobs that do not state it", "[identity]") {
  // Its default of introduction is its default, 0 (no cost budget): a job
  // from before the key has the same canonical form today, spelled out or not.
  const json before = {{"phi", 0.8}, {"rate", 1e-4}, {"run", {{"strain_max", 30.0}}}};
  json today = job_to_json(job_from_json(before));
  REQUIRE(today.at("run").at("particle_steps_max") == 0);
  CHECK(job_identity(today).canonical == R"({"numerics":{"skin":"auto"},"phi":0.8,"rate":0.0001,"run":{"strain_max":30.0}})");
  CHECK(job_identity(today).id == job_identity(before).id);
  // A job that states a budget runs differently: another job.
  today["run"]["particle_steps_max"] = 1000000;
  CHECK(job_identity(today).id != job_identity(before).id);
}
