#pragma once
// The grid syntax of `rheosweep submit` and `rheosweep run` (docs/store.md):
//   list       0.78,0.79          the values as written
//   range      0.76:0.80:0.01     start:stop:step, inclusive; value k is
//                                 start + k*step rounded to 12 significant
//                                 digits, so 0.76 + 4*0.01 is 0.8, not
//                                 0.8000000000000000444
//   log range  1e-6:1e-3:7log     7 points log-spaced from start to stop,
//                                 both included (rounded the same way)
// and a grid file (JSON) with the same meaning:
//   {"sweep": "NAME", "phi": [0.78, 0.79] or "0.76:0.80:0.01",
//    "rate": "1e-6:1e-3:7log", "seed": "21:28:1", "set": {"run.strain_max": 3, ...}}
// The seed axis (--seeds, optional) gives independent runs of every point:
// the same settings from other random preparations, which the report pools
// (scheduler/report_replicas.h). Its values are integers in [0, 2^64), as a
// list or a linear range; without it every job has the spec's seed.
// Bad syntax throws GridError with one line naming the field.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rheo {

struct GridError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Parses one axis; `field` names it in errors ("--phi", "grid.rate").
std::vector<double> parse_axis(const std::string& field, const std::string& text);

// The same from JSON: a string in the syntax above, a number, or a list of
// numbers.
std::vector<double> axis_from_json(const std::string& field, const nlohmann::json& value);

// The seed axis: a list "21,22" or a range "21:28:1" of integers in
// [0, 2^64), parsed as integers (no rounding), each seed at most once; from
// JSON also a number or a list of numbers. GridError names `field`.
std::vector<std::uint64_t> parse_seeds(const std::string& field, const std::string& text);
std::vector<std::uint64_t> seeds_from_json(const std::string& field, const nlohmann::json& value);

// x rounded to 12 significant digits (the grid's arithmetic).
double round12(double x);

// What a user asked for on the command line and/or in a grid file. Command
// line values override the file's; --set assignments apply after the file's
// "set".
struct GridArgs {
  std::optional<std::string> grid_file;
  std::optional<std::string> sweep;
  std::optional<std::string> phi, rate, seeds;
  std::vector<std::string> set;  // key=value, dotted keys (common/job_json.h)
};

struct SweepRequest {
  std::string sweep;
  std::vector<double> phi, rate;
  std::vector<std::uint64_t> seeds;   // empty: no seed axis (the spec's seed)
  std::vector<nlohmann::json> specs;  // phi-major, then rate, then seed; not yet validated as jobs
  // "2 phi x 3 rates" or "2 phi x 3 rates x 4 seeds", for the commands' lines.
  std::string shape() const;
};

// Throws GridError for the grid, JobError (common/job_json.h) for a malformed
// --set. The specs are validated later, by the store's submit.
SweepRequest build_sweep(const GridArgs& args);

}  // namespace rheo
