// The job contract: defaults, validation messages that name the field and the
// allowed range, and --set overrides.
#include <catch2/catch.hpp>

#include "common/job_json.h"

using nlohmann::json;
using namespace rheo;

namespace {
std::string reason(const json& j) {
  try {
    job_from_json(j);
  } catch (const JobError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("a job of phi and rate alone takes every documented default", "[job]") {
  const JobSpec job = job_from_json(json{{"phi", 0.8}, {"rate", 1e-4}});
  CHECK(job.n == 10000);
  CHECK(job.model.mu == 1.0);
  CHECK(job.model.kt == 0.5);
  CHECK(job.model.gamma_n == 0.1);
  CHECK(job.model.zeta == 0.1);
  CHECK(job.observables == std::vector<std::string>{"flow", "contacts", "dissipation", "velocities"});
}

TEST_CASE("the canonical form round-trips", "[job]") {
  JobSpec job = job_from_json(json{{"phi", 0.79}, {"rate", 3e-4}, {"n", 64}, {"seed", 7},
                                   {"observables", json::array()}});
  const json canon = job_to_json(job);
  CHECK(job_to_json(job_from_json(canon)) == canon);
  CHECK(job_from_json(canon).observables.empty());
}

TEST_CASE("bad jobs are rejected with the field and its allowed range", "[job]") {
  CHECK(reason({{"phi", 1.2}, {"rate", 1e-3}}) == "job.phi: must be in (0, 1) (got 1.2)");
  CHECK(reason({{"phi", 0.8}, {"rate", -1}}) == "job.rate: must be >= 0 (got -1)");
  CHECK(reason({{"phi", 0.8}, {"rate", 1e-3}, {"n", 7}}).rfind("job.n: must be even", 0) == 0);
  CHECK(reason({{"phi", 0.8}, {"rate", 1e-3}, {"n", 2}}).rfind("job.n: must be an integer in [4,", 0) == 0);
  CHECK(reason({{"phi", 0.8}, {"rate", 1e-3}, {"numerics", {{"dt", 0}}}}) ==
        "job.numerics.dt: must be \"auto\" or a number in (0, 1] (got 0)");
  CHECK(reason({{"phi", 0.8}, {"rate", 1e-3}, {"observables", {"flow", "vorticity"}}})
            .rfind("job.observables[1]: must be one of flow,", 0) == 0);
  CHECK(reason({{"phi", 0.8}, {"rate", 1e-3}, {"model", {{"muu", 1}}}}).rfind("job.model.muu: unknown key", 0) == 0);
  CHECK(reason({{"rate", 1e-3}}) == "job.phi: required");
  CHECK(reason({{"phi", 0.8}, {"rate", 1e-3}, {"numerics", {{"skin", "fast"}}}}) ==
        "job.numerics.skin: must be \"auto\" or a number in (0, 5] (got \"fast\")");
  CHECK(reason({{"phi", 0.8}, {"rate", 1e-3}, {"numerics", {{"skin", 0}}}}) ==
        "job.numerics.skin: must be \"auto\" or a number in (0, 5] (got 0)");
}

TEST_CASE("the Verlet skin is \"auto\" by default, or a number, and round-trips either way", "[job]") {
  const JobSpec dflt = job_from_json(json{{"phi", 0.8}, {"rate", 1e-4}});
  CHECK_FALSE(dflt.numerics.skin.has_value());
  CHECK(job_to_json(dflt).at("numerics").at("skin") == "auto");
  const JobSpec fixed = job_from_json(json{{"phi", 0.8}, {"rate", 1e-4}, {"numerics", {{"skin", 0.2}}}});
  REQUIRE(fixed.numerics.skin.has_value());
  CHECK(*fixed.numerics.skin == 0.2);
  CHECK(job_to_json(job_from_json(job_to_json(fixed))) == job_to_json(fixed));
  json j{{"phi", 0.8}, {"rate", 1e-3}, {"numerics", {{"skin", 0.3}}}};
  apply_overrides(j, {"numerics.skin=auto"});
  CHECK_FALSE(job_from_json(j).numerics.skin.has_value());
}

TEST_CASE("set overrides dotted keys, numbers and observable lists", "[job]") {
  json j{{"phi", 0.8}, {"rate", 1e-3}};
  apply_overrides(j, {"run.strain_max=3", "n=64", "observables=flow,contacts", "model.mu=0"});
  const JobSpec job = job_from_json(j);
  CHECK(job.run.strain_max == 3.0);
  CHECK(job.n == 64);
  CHECK(job.model.mu == 0.0);
  CHECK(job.observables == std::vector<std::string>{"flow", "contacts"});
  CHECK_THROWS_AS(apply_overrides(j, {"novalue"}), JobError);
}
