// The microstructure accumulator (worker/run/microstructure.h): only the
// requested groups, the names of docs/analysis.md, and a checkpoint that resumes to
// the same bits.
#include <catch2/catch.hpp>

#include <filesystem>

#include "common/result_json.h"
#include "tests/unit/lattice_fixtures.h"
#include "worker/bench/disordered_packing.h"
#include "worker/run/microstructure.h"

using namespace rheo;

namespace {
JobSpec job_with(std::vector<std::string> groups) {
  JobSpec j;
  j.phi = 0.8;
  j.rate = 1e-3;
  j.observables = std::move(groups);
  return j;
}
}  // namespace

TEST_CASE("no microstructure group: inactive, nothing in the result") {
  MicrostructureAccumulator m(job_with({"flow", "contacts"}));
  CHECK_FALSE(m.active());
  Result r;
  m.finish(r);
  CHECK(r.observables.empty());
  CHECK(r.functions.empty());
}

TEST_CASE("loops on a square lattice: the names of docs/analysis.md with their values") {
  MicrostructureAccumulator m(job_with({"loops"}));
  REQUIRE(m.active());
  const auto c = test::square_lattice(8);
  m.sample(c);
  m.sample(c);
  Result r;
  m.finish(r);
  CHECK(r.observables.at("n_loops").mean == Approx(1.0));
  CHECK(r.observables.at("n4").mean == Approx(1.0));
  CHECK(r.observables.at("n3").mean == 0.0);
  CHECK(r.observables.at("n9plus").mean == 0.0);
  CHECK(r.observables.at("n3_over_nl").mean == 0.0);
  CHECK(r.observables.at("stick_n4").mean == Approx(1.0));
  CHECK(r.observables.at("euler_defect").mean == 0.0);
  CHECK(r.observables.at("n4").n_eff == 2.0);
  CHECK(r.observables.at("n4").stderr_ == 0.0);  // identical samples
  CHECK(r.functions.empty());
  CHECK(r.observables.count("xi_v") == 0);  // correlations not asked for
}

TEST_CASE("all groups on a random packing, and a checkpoint in the middle resumes bit for bit") {
  const JobSpec job = job_with({"correlations", "connectivity", "loops", "snapshot"});
  std::vector<Configuration> cs;
  for (std::uint64_t s = 1; s <= 4; ++s) cs.push_back(bench::disordered_packing(300, 0.84, s, 0.1 * s));
  MicrostructureAccumulator straight(job);
  for (const auto& c : cs) straight.sample(c);

  MicrostructureAccumulator first(job);
  first.sample(cs[0]);
  first.sample(cs[1]);
  BlobWriter w;
  first.save(w);
  const auto blob = w.finish();
  MicrostructureAccumulator resumed(job);
  BlobReader rd(blob);
  resumed.load(rd);
  CHECK(rd.at_end());
  resumed.sample(cs[2]);
  resumed.sample(cs[3]);

  Result a, b;
  straight.finish(a);
  resumed.finish(b);
  CHECK(result_to_json(a)["observables"].dump() == result_to_json(b)["observables"].dump());
  CHECK(result_to_json(a)["functions"].dump() == result_to_json(b)["functions"].dump());
  for (const char* name : {"C_v", "C_absomega", "C_omega", "P_q"}) {
    INFO(name);
    REQUIRE(a.functions.count(name) == 1);
    CHECK(a.functions.at(name).x.size() == a.functions.at(name).err.size());
    CHECK_FALSE(a.functions.at(name).x.empty());
  }
  CHECK(a.observables.count("n_loops") == 1);
  CHECK(a.observables.at("n_loops").n_eff == 4.0);
  REQUIRE(straight.last_configuration() != nullptr);
  CHECK(straight.last_configuration()->x == cs[3].x);
  REQUIRE(resumed.last_configuration() != nullptr);
  CHECK(resumed.last_configuration()->x == cs[3].x);
}

TEST_CASE("a checkpoint from other groups is refused") {
  MicrostructureAccumulator m(job_with({"loops"}));
  BlobWriter w;
  m.save(w);
  const auto blob = w.finish();
  MicrostructureAccumulator other(job_with({"connectivity"}));
  BlobReader rd(blob);
  CHECK_THROWS_WITH(other.load(rd), Catch::Contains("other observable groups"));
}

TEST_CASE("write_snapshot writes xyz, contacts, png and svg") {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test_output";
  std::filesystem::create_directories(dir);
  const std::string prefix = (dir / "snap").string();
  auto c = bench::disordered_packing(60, 0.84, 3);
  c.contacts.push_back({0, 1, 0.1, 0.01, true});
  write_snapshot(c, prefix);
  for (const char* ext : {".xyz", ".contacts.dat", ".png", ".svg"})
    CHECK(std::filesystem::file_size(prefix + ext) > 0);
}

TEST_CASE("a configuration that cannot be analysed is refused with the field, and nothing is counted") {
  MicrostructureAccumulator m(job_with({"loops"}));
  auto c = test::square_lattice(4);
  c.radius.pop_back();
  CHECK_THROWS_WITH(m.sample(c), "configuration.radius: 15 values for 16 particles");
  c = test::square_lattice(4);
  c.contacts.push_back({3, 16});
  CHECK_THROWS_WITH(m.sample(c), Catch::StartsWith("configuration.contacts: contact 0 pairs (3, 16)"));
  c = test::square_lattice(4);
  c.L = 0;
  CHECK_THROWS_WITH(m.sample(c), Catch::StartsWith("configuration.L: must be a finite number > 0"));
  CHECK(m.samples() == 0);
}
