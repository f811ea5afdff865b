// `rheosweep-worker analyze` (worker/run/analyze_command.h): one file in,
// the result's JSON layout out, one-line refusals.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/unit/lattice_fixtures.h"
#include "worker/io/xyz.h"
#include "worker/run/analyze_command.h"

using namespace rheo;

namespace {
std::string scratch_file(const std::string& name) {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test_output";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}
}  // namespace

TEST_CASE("analyze a triangular lattice file: n3 = n_l = 2 in the observables") {
  const std::string path = scratch_file("triangular.xyz");
  io::write_xyz_file(path, test::triangular_lattice());
  AnalyzeOptions o;
  o.path = path;
  o.observables = {"loops", "connectivity"};
  std::ostringstream out, err;
  REQUIRE(analyze_command(o, out, err) == 0);
  const auto j = nlohmann::json::parse(out.str());
  CHECK(j["observables"]["n3"]["mean"] == Approx(2.0));
  CHECK(j["observables"]["n_loops"]["mean"] == Approx(2.0));
  CHECK(j["observables"]["n3_over_nl"]["mean"] == Approx(1.0));
  CHECK(j["observables"]["euler_defect"]["mean"] == 0.0);
  CHECK(j["observables"]["n3"]["n_eff"] == 1.0);
  // Every particle has z = 6, so q = 6 everywhere: P(q) is one bin of 1/0.2.
  const auto& p = j["functions"]["P_q"];
  for (std::size_t k = 0; k < p["x"].size(); ++k)
    CHECK(p["value"][k].get<double>() == Approx(p["x"][k].get<double>() == Approx(6.1) ? 5.0 : 0.0));
  CHECK(err.str().empty());
}

TEST_CASE("analyze refuses unknown groups and broken files in one line") {
  AnalyzeOptions o;
  o.path = scratch_file("missing.xyz");
  std::filesystem::remove(o.path);
  std::ostringstream out, err;
  CHECK(analyze_command(o, out, err) == 2);
  CHECK(err.str().find("missing.xyz: cannot open") != std::string::npos);
  o.observables = {"loops", "flux"};
  std::ostringstream out2, err2;
  CHECK(analyze_command(o, out2, err2) == 2);
  CHECK(err2.str().find("unknown group 'flux'") != std::string::npos);
  CHECK(out.str().empty());
  CHECK(out2.str().empty());
}
