// `rheosweep-worker run` and `validate` through the real binary: --set
// overrides reach the job, a bad job exits 2 with one line naming the field,
// and the result written with --out is the result JSON.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "common/job_json.h"
#include "common/result_json.h"

namespace {

const std::string kWorker = std::string(RHEO_BINARY_DIR) + "/worker/rheosweep-worker";
// One folder per process: ctest runs the test cases in parallel.
const std::string kTmp = std::string(RHEO_BINARY_DIR) + "/tests/worker_cli_tmp/" + std::to_string(getpid());

struct Outcome {
  int code = -1;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Outcome run(const std::string& args) {
  std::system(("mkdir -p " + kTmp).c_str());
  const std::string out = kTmp + "/stdout", err = kTmp + "/stderr";
  const int status = std::system((kWorker + " " + args + " >" + out + " 2>" + err).c_str());
  Outcome o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = slurp(out);
  o.err = slurp(err);
  return o;
}

std::string write_job(const std::string& name, const std::string& text) {
  std::system(("mkdir -p " + kTmp).c_str());
  const std::string path = kTmp + "/" + name;
  std::ofstream(path) << text;
  return path;
}

const char* kSmallJob = R"({"phi": 0.8, "rate": 0.01, "n": 64, "seed": 3,
  "run": {"strain_max": 1.0, "strain_transient_min": 0.2}})";

}  // namespace

TEST_CASE("run prints the result JSON, with --set applied to the job", "[cli]") {
  const std::string job = write_job("small.json", kSmallJob);
  const Outcome o = run("run " + job + " --set run.strain_max=0.4 --set observables=flow");
  REQUIRE(o.code == 0);
  const auto j = nlohmann::json::parse(o.out);
  const rheo::Result r = rheo::result_from_json(j);
  CHECK(r.job.run.strain_max == 0.4);
  CHECK(r.job.observables == std::vector<std::string>{"flow"});
  CHECK(r.steps == 800);  // 0.4 / (0.01 * 0.05)
  CHECK(r.observables.count("mu_m") == 1);
  CHECK(r.observables.count("z") == 0);
}

TEST_CASE("run --out writes the result file and --format table prints a table", "[cli]") {
  const std::string job = write_job("small.json", kSmallJob);
  const std::string out = kTmp + "/result.json";
  std::remove(out.c_str());
  const Outcome o = run("run " + job + " --out " + out + " --format table");
  REQUIRE(o.code == 0);
  CHECK(rheo::result_from_json(nlohmann::json::parse(slurp(out))).job.n == 64);
  CHECK(o.out.find("status    ") != std::string::npos);
  CHECK(o.out.find("sigma") != std::string::npos);
  CHECK(o.out.find(" ± ") != std::string::npos);
}

TEST_CASE("a bad job exits 2 with a one-line reason naming the field", "[cli]") {
  const std::string job = write_job("small.json", kSmallJob);
  Outcome o = run("run " + job + " --set phi=1.5");
  CHECK(o.code == 2);
  CHECK(o.err == "job.phi: must be in (0, 1) (got 1.5)\n");
  CHECK(o.out.empty());

  o = run("run " + write_job("odd.json", R"({"phi": 0.8, "rate": 0.01, "n": 7})"));
  CHECK(o.code == 2);
  CHECK(o.err.rfind("job.n: must be even", 0) == 0);

  o = run("run " + kTmp + "/does_not_exist.json");
  CHECK(o.code == 2);
  CHECK(o.err.find("cannot open") != std::string::npos);
}

TEST_CASE("validate exits 0 on a good job and 2 with the reason on a bad one", "[cli]") {
  CHECK(run("validate " + write_job("small.json", kSmallJob)).code == 0);
  const Outcome o = run("validate " + write_job("typo.json", R"({"phi": 0.8, "rate": 0.01, "modle": {}})"));
  CHECK(o.code == 2);
  CHECK(o.err.rfind("job.modle: unknown key", 0) == 0);
  CHECK(std::count(o.err.begin(), o.err.end(), '\n') == 1);
}

TEST_CASE("run --checkpoint keeps the final state and --resume extends it to the longer job's bits", "[cli]") {
  const std::string job = write_job("small.json", kSmallJob);
  const std::string ckpt = kTmp + "/state.ckpt";
  std::remove(ckpt.c_str());
  REQUIRE(run("run " + job + " --set run.strain_max=0.5 --checkpoint " + ckpt).code == 0);
  REQUIRE(!slurp(ckpt).empty());
  const Outcome extended = run("run " + job + " --resume " + ckpt);
  const Outcome at_once = run("run " + job);
  REQUIRE(extended.code == 0);
  REQUIRE(at_once.code == 0);
  auto a = nlohmann::json::parse(extended.out), b = nlohmann::json::parse(at_once.out);
  for (auto* j : {&a, &b}) {
    j->erase("wall_s");
    j->erase("particle_steps_per_s");
  }
  CHECK(a == b);

  const Outcome foreign = run("run " + job + " --set seed=4 --resume " + ckpt);
  CHECK(foreign.code == 1);
  CHECK(nlohmann::json::parse(foreign.out).at("status") == "invalid");
}
