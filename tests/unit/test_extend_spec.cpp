// extend's spec editing (scheduler/extend_spec.h): only a tighter
// run.rel_error or a higher run.strain_max is new; the rest of the job stays
// as it was, so the job keeps its identity (docs/store.md).
#include <catch2/catch.hpp>

#include "common/job_json.h"
#include "scheduler/extend_spec.h"

using nlohmann::json;
using namespace rheo;

namespace {

json canonical(double rel_error, double strain_max) {
  return job_to_json(job_from_json(
      {{"phi", 0.8}, {"rate", 1e-3}, {"n", 64}, {"run", {{"rel_error", rel_error}, {"strain_max", strain_max}}}}));
}

}  // namespace

TEST_CASE("extend tightens the error target and raises the strain budget, and nothing else") {
  const json spec = canonical(0.05, 10.0);
  const auto tighter = extended_spec(spec, 0.02, std::nullopt);
  REQUIRE(tighter);
  CHECK((*tighter)["run"]["rel_error"].get<double>() == 0.02);
  CHECK((*tighter)["run"]["strain_max"].get<double>() == 10.0);
  json rest = *tighter;
  rest["run"]["rel_error"] = 0.05;
  CHECK(rest == spec);  // every other key as it was

  const auto longer = extended_spec(spec, 0.05, 20.0);
  REQUIRE(longer);
  CHECK((*longer)["run"]["rel_error"].get<double>() == 0.05);
  CHECK((*longer)["run"]["strain_max"].get<double>() == 20.0);

  const auto both = extended_spec(spec, 0.01, 30.0);
  REQUIRE(both);
  CHECK((*both)["run"]["rel_error"].get<double>() == 0.01);
  CHECK((*both)["run"]["strain_max"].get<double>() == 30.0);
}

TEST_CASE("extend asks for nothing new when the target is not tighter and the budget not higher") {
  const json spec = canonical(0.05, 10.0);
  CHECK_FALSE(extended_spec(spec, 0.05, std::nullopt));
  CHECK_FALSE(extended_spec(spec, 0.10, std::nullopt));  // looser: the job already did better
  CHECK_FALSE(extended_spec(spec, 0.05, 5.0));           // a lower budget is no extension
}

TEST_CASE("extend's target is checked, naming the field and the range") {
  CHECK_NOTHROW(check_extend_target(1.0, std::nullopt));
  CHECK_THROWS_WITH(check_extend_target(0.0, std::nullopt), "extend.rel_error: must be in (0, 1] (got 0)");
  CHECK_THROWS_WITH(check_extend_target(1.5, std::nullopt), "extend.rel_error: must be in (0, 1] (got 1.5)");
  CHECK_THROWS_WITH(check_extend_target(0.01, -2.0), "extend.strain_max: must be > 0 (got -2)");
}
