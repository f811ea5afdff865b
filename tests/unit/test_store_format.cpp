// `rheosweep results` formats (scheduler/results_format.h): every format has
// the same columns: the job, every observable the results measured with its
// error and n_eff (headline ones always), N, seed, mu and every provenance
// key; CSV reads back the same doubles; the table shows each figure with its
// error; --columns selects; --phi / --rate match a value as printed.
#include <catch2/catch.hpp>

#include <cmath>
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
// Two jobs of sweep "s": (0.78, 1e-4) done with sigma 2e-4 and one observable
// beyond the headline ones (rattler_fraction, not a store column), run at
// half its stored dt (as a retry runs), (0.79, 1e-4) queued.
std::vector<ResultRow> two_rows(const TempDir& dir) {
  ManualClock clock(1000.0);
  Store s(dir.file("s.db"), &clock);
  json spec = small_job(0.78, 1e-4);
  spec["model"] = {{"mu", 0.5}};
  s.submit("s", {spec, small_job(0.79, 1e-4)});
  const auto l = s.lease_next("w", 30.0);
  REQUIRE(l->spec["phi"] == 0.78);
  json r = json::parse(result_for(l->spec, 2.0e-4));
  r["observables"]["rattler_fraction"] = {{"mean", 0.125}, {"stderr", 0.0125}, {"n_eff", 33.0}};
  r["job"]["numerics"]["dt"] = 0.5 * l->spec["numerics"]["dt"].get<double>();
  REQUIRE(s.complete(l->job_id, l->attempt, r.dump()));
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

TEST_CASE("results JSON: every observable with err and n_eff, N, seed, mu, dt, provenance", "[store][format]") {
  TempDir dir;
  const json j = json::parse(results_to_json(results_table(two_rows(dir))).dump());
  REQUIRE(j.is_array());
  REQUIRE(j.size() == 2);
  for (const json& o : j) {
    for (const char* k : {"job_id", "sweep", "phi", "rate", "state", "n", "seed", "mu", "dt", "rattler_fraction",
                          "rattler_fraction_err", "rattler_fraction_n_eff", "provenance.version"})
      CHECK(o.contains(k));
    for (const std::string& n : headline_observables()) {
      CHECK(o.contains(n));
      CHECK(o.contains(n + "_err"));
      CHECK(o.contains(n + "_n_eff"));
    }
  }
  CHECK(j[0]["state"] == "done");
  CHECK(j[0]["sigma"] == 2.0e-4);
  CHECK(j[0]["sigma_err"].get<double>() == Approx(4.0e-6));
  CHECK(j[0]["sigma_n_eff"] == 40.0);
  CHECK(j[0]["rattler_fraction"] == 0.125);  // read from the result JSON, not a store column
  CHECK(j[0]["rattler_fraction_n_eff"] == 33.0);
  CHECK(j[0]["n"] == 16);
  CHECK(j[0]["mu"] == 0.5);
  CHECK(j[0]["seed"] == 1);
  CHECK(j[0]["dt"] == 0.025);  // the dt the result ran at, not the stored spec's 0.05
  CHECK(j[0]["provenance.version"] == current_provenance().version);
  CHECK(j[0]["closure"].is_null());  // not measured by this result
  CHECK(j[1]["state"] == "queued");
  CHECK(j[1]["n"] == 16);  // from the stored job: known before it ran
  CHECK(j[1]["dt"] == 0.05);
  CHECK(j[1]["sigma"].is_null());
  CHECK(j[1]["status"].is_null());
  CHECK(j[1]["provenance.version"].is_null());
}

TEST_CASE("results CSV: header and rows of the same width, exact doubles", "[store][format]") {
  TempDir dir;
  std::ostringstream out;
  const ResultsTable t = results_table(two_rows(dir));
  write_results_csv(out, t);
  std::istringstream in(out.str());
  std::string header, row1, row2, extra;
  std::getline(in, header);
  std::getline(in, row1);
  std::getline(in, row2);
  CHECK_FALSE(std::getline(in, extra));
  const auto h = split(header), a = split(row1), b = split(row2);
  CHECK(h == t.columns);
  CHECK(a.size() == h.size());
  CHECK(b.size() == h.size());
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  };
  CHECK(a[col("state")] == "done");
  CHECK(std::stod(a[col("sigma")]) == 2.0e-4);  // round-trips exactly
  CHECK(std::stod(a[col("phi")]) == 0.78);
  CHECK(a[col("rattler_fraction_err")] == "0.0125");
  CHECK(b[col("sigma")].empty());
}

TEST_CASE("results table: each figure with its error, only measured columns", "[store][format]") {
  TempDir dir;
  std::ostringstream out;
  write_results_table(out, results_table(two_rows(dir)));
  const std::string t = out.str();
  CHECK(t.find("sigma") != std::string::npos);
  // sigma = 2e-4 with stderr 2% = 4e-6: the mean to the error's second digit.
  CHECK(t.find("2.000e-04 ± 4.0e-06") != std::string::npos);
  CHECK(t.find("0.125 ± 0.013") != std::string::npos);  // rattler_fraction 0.125 ± 0.0125: plain decimals
  CHECK(t.find("closure") == std::string::npos);
  CHECK(t.find("sigma_err") == std::string::npos);  // in the sigma cell
  CHECK_THROWS_WITH(results_format_from_string("xml"), "--format: must be table, csv or json (got \"xml\")");
}

TEST_CASE("results --columns: the named columns in that order, an unknown one is named", "[store][format]") {
  TempDir dir;
  const ResultsTable all = results_table(two_rows(dir));
  const ResultsTable t = select_columns(all, "rate,phi,sigma_err");
  CHECK(t.columns == std::vector<std::string>{"rate", "phi", "sigma_err"});
  REQUIRE(t.rows.size() == 2);
  CHECK(t.rows[0][1] == 0.78);
  CHECK(t.rows[0][2].get<double>() == Approx(4.0e-6));
  CHECK(select_columns(all, "all").columns == all.columns);
  CHECK_THROWS_WITH(select_columns(all, "phi,sigm"), Catch::StartsWith("--columns: unknown column 'sigm' (did you "
                                                                       "mean sigma?)"));
  CHECK_THROWS_WITH(select_columns(all, ","), Catch::StartsWith("--columns: give column names"));
}

TEST_CASE("results filters: a value as the table prints it, or a range", "[store][format]") {
  // The table prints rate 10^-3.5 = 0.000316227766... as 0.0003162 (%.4g):
  // that text must find it, and the neighbours of a 7-per-decade grid must not.
  const double rate = std::pow(10.0, -3.5);
  const NumberFilter printed = parse_number_filter("--rate", "0.0003162");
  CHECK(printed.matches(rate));
  CHECK_FALSE(printed.matches(rate * std::pow(10.0, 1.0 / 7)));
  CHECK_FALSE(printed.matches(rate / std::pow(10.0, 1.0 / 7)));
  // A one-digit value is no looser: 1e-4 is not 1.4e-4.
  CHECK(parse_number_filter("--rate", "1e-4").matches(1e-4));
  CHECK_FALSE(parse_number_filter("--rate", "1e-4").matches(1.4e-4));
  // Ranges include both ends, with the same tolerance.
  const NumberFilter range = parse_number_filter("--rate", "1e-4:1e-3");
  CHECK(range.matches(1e-4));
  CHECK(range.matches(rate));
  CHECK(range.matches(1e-3));
  CHECK_FALSE(range.matches(1e-5));
  CHECK_FALSE(range.matches(1.1e-3));
  CHECK_THROWS_WITH(parse_number_filter("--phi", "x"), Catch::StartsWith("--phi: must be a number or a range"));
  CHECK_THROWS_WITH(parse_number_filter("--rate", "1e-3:1e-4"), Catch::StartsWith("--rate: range LO:HI needs LO <= HI"));
}
