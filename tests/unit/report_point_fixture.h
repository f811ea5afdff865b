#pragma once
// One finished run as the report's tests build it: a point at phi 0.79,
// rate 1e-5, N 2500 (the thickening point of docs/accuracy.md) with sigma =
// mean +- err (n_eff 50), the default model and the given seed and dt.
#include <cstdint>
#include <string>

#include "scheduler/report_figure.h"

namespace rheo::report::testing {

inline Point sigma_run(std::uint64_t seed, double sigma, double err, double dt = 0.05, const std::string& id = "") {
  Point p;
  p.job_id = id.empty() ? "j" + std::to_string(seed) + "_" + std::to_string(dt) : id;
  p.phi = 0.79;
  p.rate = 1e-5;
  p.n = 2500;
  p.seed = seed;
  p.dt = dt;
  p.observables["sigma"] = {sigma, err, 50.0};
  return p;
}

}  // namespace rheo::report::testing
