#pragma once
// Shared by the store tests: a fresh SQLite file in its own temp folder, a
// manual clock, job specs, and real result JSON made with result_to_json.

#include <cstdlib>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "common/job_json.h"
#include "common/result.h"
#include "common/result_json.h"
#include "scheduler/store.h"

namespace rheo::test {

// A folder under $TMPDIR, removed with everything in it when the fixture goes.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "rheo-store-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

inline nlohmann::json small_job(double phi, double rate) {
  return {{"phi", phi}, {"rate", rate}, {"n", 16}, {"run", {{"strain_max", 2.0}, {"strain_transient_min", 0.5}}}};
}

// The result a worker would send for `spec`: converged, with sigma, p, eta,
// mu_m and z; a real Result through result_to_json, so it validates.
inline std::string result_for(const nlohmann::json& spec, double sigma = 2.0e-4, Status status = Status::converged) {
  Result r;
  r.status = status;
  if (status == Status::unstable || status == Status::invalid) r.reason = "overlap above max_overlap at strain 0.7";
  r.strain = 2.0;
  r.steady_state_strain = 0.5;
  r.steps = 4000;
  r.wall_s = 1.5;
  r.particle_steps_per_s = 4.0e4;
  r.target_met = status == Status::converged;  // what the status allows (common/result.h status_problem)
  r.job = job_from_json(spec);
  r.observables["sigma"] = {sigma, 0.02 * sigma, 40.0};
  r.observables["p"] = {sigma / 0.3, 0.01 * sigma, 40.0};
  r.observables["eta"] = {sigma / r.job.rate, 0.02 * sigma / r.job.rate, 40.0};
  r.observables["mu_m"] = {0.3, 0.003, 40.0};
  r.observables["z"] = {3.1, 0.01, 40.0};
  r.provenance = current_provenance();
  return result_to_json(r).dump();
}

}  // namespace rheo::test
