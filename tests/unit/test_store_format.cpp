// `rheosweep results` formats (scheduler/results_format.h): JSON is one array
// of objects with job_id, sweep, phi, rate, state and NAME / NAME_err for every
// headline observable; CSV has the same columns and reads back the same
// doubles; the table shows each figure with its error.
#include <catch2/catch.hpp>

#include <sstream>

#include "scheduler/results_format.h"
#include "scheduler/sqlite_schema.h"
#include "test_store_fixture.h"

using nlohmann::json;
using namespace rheo;
using rheo::test::result_for;
using rheo::test::small_job;
using rheo::test::TempDir;

namespace {
// Two jobs of sweep "s": (0.78, 1e-4) done with sigma 2e-4, (0.79, 1e-4) queued.
std::vector<ResultRow> two_rows(const TempDir& dir) {
  ManualClock clock(1000.0);
  Store s(dir.file("s.db"), &clock);
  s.submit("s", {small_job(0.78, 1e-4), small_job(0.79, 1e-4)});
  const auto l = s.lease_next("w", 30.0);
  REQUIRE(s.complete(l->job_id, l->attempt, result_for(l->spec, 2.0e-4)));
  return s.results({});
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}
}  // namespace

TEST_CASE("results JSON: one object per job with every headline NAME and NAME_err", "[store][format]") {
  TempDir dir;
  const json j = results_to_json(two_rows(dir));
  REQUIRE(j.is_array());
  REQUIRE(j.size() == 2);
  for (const json& o : j) {
    for (const char* k : {"job_id", "sweep", "phi", "rate", "state"}) CHECK(o.contains(k));
    for (const std::string& n : headline_observables()) {
      CHECK(o.contains(n));
      CHECK(o.contains(n + "_err"));
    }
  }
  CHECK(j[0]["state"] == "done");
  CHECK(j[0]["sigma"] == 2.0e-4);
  CHECK(j[0]["sigma_err"].get<double>() == Approx(4.0e-6));
  CHECK(j[0]["closure"].is_null());  // not measured by this result
  CHECK(j[1]["state"] == "queued");
  CHECK(j[1]["sigma"].is_null());
  CHECK(j[1]["status"].is_null());
}

TEST_CASE("results CSV: header and rows of the same width, exact doubles", "[store][format]") {
  TempDir dir;
  std::ostringstream out;
  write_results_csv(out, two_rows(dir));
  std::istringstream in(out.str());
  std::string header, row1, row2, extra;
  std::getline(in, header);
  std::getline(in, row1);
  std::getline(in, row2);
  CHECK_FALSE(std::getline(in, extra));
  const auto h = split(header), a = split(row1), b = split(row2);
  CHECK(h.size() == 12 + 2 * headline_observables().size());
  CHECK(a.size() == h.size());
  CHECK(b.size() == h.size());
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  };
  CHECK(a[col("state")] == "done");
  CHECK(std::stod(a[col("sigma")]) == 2.0e-4);  // round-trips exactly
  CHECK(std::stod(a[col("phi")]) == 0.78);
  CHECK(b[col("sigma")].empty());
}

TEST_CASE("results table: each figure with its error, only measured columns", "[store][format]") {
  TempDir dir;
  std::ostringstream out;
  write_results_table(out, two_rows(dir));
  const std::string t = out.str();
  CHECK(t.find("sigma") != std::string::npos);
  // sigma = 2e-4 with stderr 2% = 4e-6: the mean to the error's second digit.
  CHECK(t.find("2.000e-04 ± 4.0e-06") != std::string::npos);
  CHECK(t.find("closure") == std::string::npos);
  CHECK_THROWS_WITH(results_format_from_string("xml"), "--format: must be table, csv or json (got \"xml\")");
}
