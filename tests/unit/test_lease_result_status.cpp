// What a result's status allows of its target_met (scheduler/lease_checks.h,
// docs/result.md "How a run ends"): converged means the target was met;
// budget_exhausted, unstable and invalid mean it was not; planned_length,
// the planned rule's end, goes either way by its final estimate and belongs
// only to a job with run.stopping "planned". result_from_json refuses the
// same (one rule, common/result.h status_problem).
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "common/job_json.h"
#include "common/result_json.h"
#include "scheduler/lease_checks.h"

using nlohmann::json;

TEST_CASE("a result's target_met must agree with its status, and planned_length may go either way",
          "[lease][stopping]") {
  const json spec = rheo::job_to_json(rheo::job_from_json(json::parse(
      R"({"phi": 0.8, "rate": 1e-2, "n": 64, "run": {"strain_max": 20, "rel_error": 0.05, "stopping": "planned"}})")));
  auto result = [&](const char* status, bool met) {
    return json{{"status", status}, {"target_met", met}, {"strain", 10.0}, {"job", spec}};
  };
  CHECK(rheo::result_problem(result("converged", true), spec).empty());
  CHECK(rheo::result_problem(result("planned_length", true), spec).empty());
  CHECK(rheo::result_problem(result("planned_length", false), spec).empty());
  CHECK(rheo::result_problem(result("budget_exhausted", false), spec).empty());
  CHECK(rheo::result_problem(result("converged", false), spec) ==
        "result.target_met: false contradicts status converged (true when converged, either when planned_length, "
        "false otherwise)");
  // planned_length only for a job with the planned rule.
  const json sequential = rheo::job_to_json(rheo::job_from_json(
      json::parse(R"({"phi": 0.8, "rate": 1e-2, "n": 64, "run": {"strain_max": 20, "rel_error": 0.05}})")));
  json r = result("planned_length", false);
  r["job"] = sequential;
  CHECK(rheo::result_problem(r, sequential) ==
        "result.status: planned_length belongs to a job with run.stopping \"planned\"");
  for (const char* s : {"budget_exhausted", "unstable", "invalid"})
    CHECK(rheo::result_problem(result(s, true), spec) ==
          std::string("result.target_met: true contradicts status ") + s +
              " (true when converged, either when planned_length, false otherwise)");
}

TEST_CASE("result_from_json refuses a status its target_met or its job contradicts", "[result][stopping]") {
  rheo::Result r;
  r.status = rheo::Status::converged;
  r.target_met = true;
  r.job = rheo::job_from_json(json::parse(R"({"phi": 0.8, "rate": 1e-2, "n": 64})"));
  CHECK_NOTHROW(rheo::result_from_json(rheo::result_to_json(r)));
  r.target_met = false;
  CHECK_THROWS_WITH(rheo::result_from_json(rheo::result_to_json(r)),
                    "result.target_met: false contradicts status converged (true when converged, either when "
                    "planned_length, false otherwise)");
  r.status = rheo::Status::planned_length;
  CHECK_THROWS_WITH(rheo::result_from_json(rheo::result_to_json(r)),
                    "result.status: planned_length belongs to a job with run.stopping \"planned\"");
  r.job.run.stopping = rheo::RunParams::Stopping::planned;
  for (const bool met : {false, true}) {
    r.target_met = met;
    CHECK(rheo::result_from_json(rheo::result_to_json(r)).status == rheo::Status::planned_length);
  }
}
