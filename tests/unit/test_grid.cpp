// The grid syntax (scheduler/grid.h): lists, inclusive ranges that survive
// binary rounding, log ranges with exact ends, grid files with the same
// meaning, and one-line errors that name the field.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include "common/job_json.h"
#include "scheduler/grid.h"
#include "test_store_fixture.h"

using nlohmann::json;
using namespace rheo;
using V = std::vector<double>;

namespace {
std::string error_of(const std::string& field, const std::string& text) {
  try {
    parse_axis(field, text);
  } catch (const GridError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("a list is the values as written", "[grid]") {
  CHECK(parse_axis("--phi", "0.78,0.79") == V{0.78, 0.79});
  CHECK(parse_axis("--phi", " 0.78 , 0.79 ") == V{0.78, 0.79});
  CHECK(parse_axis("--rate", "1e-4") == V{1e-4});
}

TEST_CASE("a range is inclusive and lands on the decimal values", "[grid]") {
  // (0.80 - 0.76) / 0.01 = 3.9999999999999996 in binary: a naive loop would
  // stop at 0.79 or give 0.8000000000000000444; the grid gives 0.80 exactly.
  CHECK(parse_axis("--phi", "0.76:0.80:0.01") == V{0.76, 0.77, 0.78, 0.79, 0.80});
  CHECK(parse_axis("--phi", "0.1:0.3:0.1") == V{0.1, 0.2, 0.3});  // 0.1 + 2*0.1 = 0.30000000000000004
  CHECK(parse_axis("--phi", "0:1:0.3") == V{0.0, 0.3, 0.6, 0.9});  // stop not on the grid: not passed
  CHECK(parse_axis("--phi", "0.5:0.5:0.1") == V{0.5});
}

TEST_CASE("a log range has N points, both ends exact, equal ratios between", "[grid]") {
  const V r = parse_axis("--rate", "1e-6:1e-3:7log");
  // 3 decades in 6 intervals: ratio 10^(1/2) between neighbours.
  REQUIRE(r.size() == 7);
  CHECK(r.front() == 1e-6);
  CHECK(r.back() == 1e-3);
  CHECK(r[2] == 1e-5);
  CHECK(r[4] == 1e-4);
  for (std::size_t k = 1; k < r.size(); ++k) CHECK(r[k] / r[k - 1] == Approx(std::sqrt(10.0)).epsilon(1e-10));
  CHECK(parse_axis("--rate", "1e-6:1e-2:5log") == V{1e-6, 1e-5, 1e-4, 1e-3, 1e-2});
}

TEST_CASE("bad axis syntax gives one line naming the field", "[grid]") {
  CHECK(error_of("--phi", "0.78,abc") == "--phi: list value 'abc' is not a finite number");
  CHECK(error_of("--phi", "0.78,,0.79") == "--phi: empty list value");
  CHECK(error_of("--phi", "0.7::0.1") == "--phi: empty range stop");
  CHECK(error_of("--phi", "") .rfind("--phi: empty", 0) == 0);
  CHECK(error_of("--phi", "0.8:0.7:0.01") == "--phi: range stop must be >= start (start:stop:step)");
  CHECK(error_of("--phi", "0.7:0.8:0") == "--phi: range step must be > 0 (start:stop:step)");
  CHECK(error_of("--phi", "0.7:0.8:-0.1") == "--phi: range step must be > 0 (start:stop:step)");
  CHECK(error_of("--phi", "0.7:0.8") == "--phi: a range is start:stop:step or start:stop:Nlog (got '0.7:0.8')");
  CHECK(error_of("--rate", "0:1e-3:7log") == "--rate: log range ends must be > 0");
  CHECK(error_of("--rate", "1e-6:1e-3:1log").rfind("--rate: log range needs a point count >= 2", 0) == 0);
  CHECK(error_of("--rate", "1e-6:1e-3:xlog").rfind("--rate: log range needs a point count", 0) == 0);
  CHECK(error_of("--rate", "1e-9:1:1e-12").rfind("--rate: range has more than", 0) == 0);
  CHECK(error_of("--rate", "1,2:3:1").rfind("--rate: use either a list", 0) == 0);
  CHECK(error_of("--rate", "nan") == "--rate: list value 'nan' is not a finite number");
}

TEST_CASE("command-line grid: phi-major specs with --set applied", "[grid]") {
  GridArgs a;
  a.sweep = "s1";
  a.phi = "0.78,0.79";
  a.rate = "1e-5:1e-3:3log";
  a.set = {"run.strain_max=3", "n=64"};
  const SweepRequest r = build_sweep(a);
  CHECK(r.sweep == "s1");
  REQUIRE(r.specs.size() == 6);
  CHECK(r.specs[0] == json{{"phi", 0.78}, {"rate", 1e-5}, {"n", 64}, {"run", {{"strain_max", 3}}}});
  CHECK(r.specs[1].at("rate") == 1e-4);
  CHECK(r.specs[5].at("phi") == 0.79);
  CHECK(r.specs[5].at("rate") == 1e-3);
  for (const json& s : r.specs) CHECK_NOTHROW(job_from_json(s));
}

TEST_CASE("a grid file means the same as the flags, flags override it", "[grid]") {
  rheo::test::TempDir dir;
  const std::string path = dir.file("grid.json");
  std::ofstream(path) << R"({"sweep": "file-sweep", "phi": "0.78:0.79:0.01", "rate": [1e-5, 1e-4],
                             "set": {"run.strain_max": 3, "n": 64, "observables": ["flow"]}})";
  GridArgs file_only;
  file_only.grid_file = path;
  GridArgs flags;
  flags.sweep = "file-sweep";
  flags.phi = "0.78,0.79";
  flags.rate = "1e-5,1e-4";
  flags.set = {"run.strain_max=3", "n=64", "observables=flow"};
  const SweepRequest a = build_sweep(file_only), b = build_sweep(flags);
  CHECK(a.sweep == b.sweep);
  CHECK(a.specs == b.specs);

  GridArgs both = file_only;
  both.sweep = "other";
  both.rate = "1e-3";
  both.set = {"n=128"};
  const SweepRequest c = build_sweep(both);
  CHECK(c.sweep == "other");
  REQUIRE(c.specs.size() == 2);
  CHECK(c.specs[0].at("rate") == 1e-3);
  CHECK(c.specs[0].at("n") == 128);  // --set after the file's set
}

TEST_CASE("bad grid files and missing axes are named", "[grid]") {
  rheo::test::TempDir dir;
  auto err = [&](const std::string& text) {
    const std::string path = dir.file("g.json");
    std::ofstream(path) << text;
    GridArgs a;
    a.grid_file = path;
    try {
      build_sweep(a);
    } catch (const std::invalid_argument& e) {
      // The message names the file first: "grid PATH: " or "--grid PATH: ".
      const std::string m = e.what();
      const auto at = m.find(path + ": ");
      return at == std::string::npos ? m : m.substr(at + path.size() + 2);
    }
    return std::string();
  };
  CHECK(err(R"({"sweep": "s", "phi": [0.78], "rate": [1e-4], "rates": 1})") ==
        "rates: unknown key; allowed: sweep, phi, rate, seed, set");
  CHECK(err(R"({"sweep": "s", "phi": [0.78, "x"], "rate": [1e-4]})") == "phi[1]: must be a number (got \"x\")");
  CHECK(err(R"({"sweep": "s", "phi": "0.8:0.7:0.1", "rate": [1e-4]})") ==
        "phi: range stop must be >= start (start:stop:step)");
  CHECK(err(R"({"sweep": "s", "phi": [0.78], "rate": [1e-4], "set": [1]})").rfind("set: must be an object", 0) == 0);
  CHECK(err("{not json").find("not valid JSON") != std::string::npos);
  GridArgs none;
  none.sweep = "s";
  none.rate = "1e-4";
  CHECK_THROWS_WITH(build_sweep(none), "--phi: required (or \"phi\" in the grid file)");
  GridArgs clash = none;
  clash.phi = "0.8";
  clash.set = {"phi=0.7"};
  CHECK_THROWS_WITH(build_sweep(clash), "--set phi: the grid sets phi; use --phi instead");
}

TEST_CASE("a seed axis gives independent runs of every point, seed innermost", "[grid]") {
  rheo::test::TempDir dir;
  GridArgs a;
  a.sweep = "s";
  a.phi = "0.79";
  a.rate = "1e-5,1e-4";
  a.seeds = "21:23:1";
  a.set = {"n=64"};
  const SweepRequest r = build_sweep(a);
  REQUIRE(r.specs.size() == 6);
  CHECK(r.seeds == std::vector<std::uint64_t>{21, 22, 23});
  CHECK(r.shape() == "1 phi x 2 rates x 3 seeds");
  CHECK(r.specs[0] == json{{"phi", 0.79}, {"rate", 1e-5}, {"n", 64}, {"seed", 21}});
  CHECK(r.specs[2].at("seed") == 23);
  CHECK(r.specs[3].at("rate") == 1e-4);
  CHECK(r.specs[3].at("seed") == 21);
  for (const json& s : r.specs) CHECK(job_from_json(s).seed == s.at("seed").get<std::uint64_t>());
  // Without the axis the spec's seed stays, and the shape says nothing of seeds.
  a.seeds.reset();
  CHECK(build_sweep(a).shape() == "1 phi x 2 rates");
  CHECK_FALSE(build_sweep(a).specs[0].contains("seed"));
  // Seeds are integers, never rounded: 15 digits stay 15 digits.
  a.seeds = "123456789012345:123456789012347:1";
  const SweepRequest big = build_sweep(a);
  CHECK(big.seeds == std::vector<std::uint64_t>{123456789012345, 123456789012346, 123456789012347});
  CHECK(big.specs[1].at("seed") == 123456789012346u);
  // The grid file's "seed" means the same, as a list or as a range.
  const std::string path = dir.file("g.json");
  std::ofstream(path) << R"({"sweep": "s", "phi": 0.79, "rate": [1e-5, 1e-4], "seed": [21, 22, 23], "set": {"n": 64}})";
  GridArgs file;
  file.grid_file = path;
  CHECK(build_sweep(file).specs == r.specs);
  std::ofstream(path) << R"({"sweep": "s", "phi": 0.79, "rate": [1e-5, 1e-4], "seed": "21:23:1", "set": {"n": 64}})";
  CHECK(build_sweep(file).specs == r.specs);
  std::ofstream(path) << R"({"sweep": "s", "phi": 0.79, "rate": [1e-5], "seed": [21, 2.5]})";
  CHECK_THROWS_WITH(build_sweep(file), Catch::EndsWith(": seed[1]: seeds are integers in [0, 2^64) (got 2.5)"));
}

TEST_CASE("bad seed axes are named with what is allowed", "[grid]") {
  auto err = [](const std::string& seeds, std::vector<std::string> set = {}) {
    GridArgs a;
    a.sweep = "s";
    a.phi = "0.8";
    a.rate = "1e-4";
    a.seeds = seeds;
    a.set = std::move(set);
    try {
      build_sweep(a);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string allowed = "': seeds are integers in [0, 2^64)";
  CHECK(err("21.5") == "--seeds: list value '21.5" + allowed);
  CHECK(err("-1,2") == "--seeds: list value '-1" + allowed);
  CHECK(err("1e3") == "--seeds: list value '1e3" + allowed);
  CHECK(err("18446744073709551616") == "--seeds: list value '18446744073709551616" + allowed);
  CHECK(err("1:3:0.5") == "--seeds: range step '0.5" + allowed);
  CHECK(err("x") == "--seeds: list value 'x" + allowed);
  CHECK(err("3,4,3") == "--seeds: seed 3 is given twice");
  CHECK(err("5:1:1") == "--seeds: range stop must be >= start (start:stop:step)");
  CHECK(err("1:5:0") == "--seeds: range step must be > 0 (start:stop:step)");
  CHECK(err("1:5") == "--seeds: a seed range is start:stop:step (got '1:5')");
  CHECK(err("0:18446744073709551615:1").rfind("--seeds: range has more than", 0) == 0);
  CHECK(err("1,2", {"seed=5"}) == "--set seed: the grid has a seed axis; put the seed in --seeds");
  CHECK(err("18446744073709551615").empty());
  CHECK(err("7").empty());
}
