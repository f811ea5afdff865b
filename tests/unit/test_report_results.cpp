// The report's input from result JSON files (report_results.cpp): one
// object, an array, JSON lines, a directory; job ids as the store gives
// them; the snapshot picture beside a result; refusals naming the file.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "common/job_json.h"
#include "common/result_json.h"
#include "scheduler/job_identity.h"
#include "scheduler/report.h"

namespace fs = std::filesystem;
using rheo::report::load_result_files;

namespace {

rheo::Result result(double phi, double rate, rheo::Status status) {
  rheo::Result r;
  r.status = status;
  r.target_met = status == rheo::Status::converged;
  r.job.phi = phi;
  r.job.rate = rate;
  r.job.n = 256;
  r.job.model.mu = 0.5;
  r.strain = 3.0;
  r.steps = 100;
  r.observables["sigma"] = {1e-3 * rate / 1e-3, 1e-5, 20};
  r.functions["P_q"] = {{2.0, 3.0}, {0.4, 0.6}, {0.01, 0.02}};
  r.notes["steady_samples"] = "300";
  return r;
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("rheo-report-results-" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace

TEST_CASE("result files: one object, an array, JSON lines and a directory give the same points", "[report]") {
  TempDir t;
  const auto a = rheo::result_to_json(result(0.8, 1e-3, rheo::Status::converged));
  const auto b = rheo::result_to_json(result(0.78, 1e-2, rheo::Status::budget_exhausted));
  const auto bad = rheo::result_to_json(result(0.8, 1e-4, rheo::Status::unstable));
  fs::create_directories(t.path / "one");
  write(t.path / "one" / "a.json", a.dump(2));
  write(t.path / "one" / "b.json", b.dump());
  write(t.path / "one" / "a.snapshot.png", "png");
  write(t.path / "array.json", nlohmann::json::array({a, b, bad}).dump());
  write(t.path / "lines.jsonl", a.dump() + "\n\n" + b.dump() + "\n");

  const auto from_dir = load_result_files({(t.path / "one").string()});
  const auto from_array = load_result_files({(t.path / "array.json").string()});
  const auto from_lines = load_result_files({(t.path / "lines.jsonl").string()});
  // The same jobs given twice (a folder and a file in it) count once.
  const auto twice = load_result_files({(t.path / "one").string(), (t.path / "one" / "a.json").string()});
  CHECK(twice.points.size() == 2);
  CHECK(twice.counts.at("converged") == 1);
  for (const auto* d : {&from_dir, &from_array, &from_lines}) {
    REQUIRE(d->points.size() == 2);
    // Sorted by (phi, rate); the job as run gives N, mu and the store's job id.
    CHECK(d->points[0].phi == 0.78);
    CHECK(d->points[0].status == "budget_exhausted");
    CHECK_FALSE(d->points[0].ended_by_rule());
    CHECK(d->points[1].n == 256);
    CHECK(d->points[1].mu == 0.5);
    CHECK(d->points[1].job_id == rheo::job_identity(a.at("job")).id);
    CHECK(d->points[1].observables.at("sigma").mean == 1e-3);
    CHECK(d->points[1].functions.at("P_q").value == std::vector<double>{0.4, 0.6});
    CHECK_FALSE(d->points[1].result_json.empty());
  }
  // The unstable result is counted, not plotted.
  CHECK(from_array.counts.at("unstable") == 1);
  CHECK(from_array.counts.at("converged") == 1);
  // a.json's snapshot is a.snapshot.png beside it.
  CHECK(from_dir.points[1].snapshot_png == (t.path / "one" / "a.snapshot.png").string());
  CHECK(from_dir.points[0].snapshot_png.empty());
}

TEST_CASE("result files: a missing path or a file that is not a result is refused by name", "[report]") {
  TempDir t;
  write(t.path / "flat.json", R"([{"job_id": "x", "phi": 0.8, "rate": 0.001, "sigma": 1e-3}])");
  write(t.path / "broken.jsonl", "{\"a\": 1}\n{not json\n");
  auto message = [](const std::vector<std::string>& paths) {
    try {
      load_result_files(paths);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(message({(t.path / "nosuch.json").string()}), Catch::Contains("no such file or directory"));
  const std::string flat = message({(t.path / "flat.json").string()});
  CHECK_THAT(flat, Catch::Contains("flat.json"));
  CHECK_THAT(flat, Catch::Contains("not a result JSON"));
  CHECK_THAT(message({(t.path / "broken.jsonl").string()}), Catch::Contains("broken.jsonl:2"));
  fs::create_directories(t.path / "empty");
  CHECK_THAT(message({(t.path / "empty").string()}), Catch::Contains("no *.json files"));
}
