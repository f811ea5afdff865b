#pragma once
// The microstructure accumulator: the seam between the job runner and the
// analysis (worker/analysis/). The runner hands it one Configuration every
// job.run.analysis_strain of steady-state strain; it runs only the groups the
// job asked for (correlations, connectivity, loops, snapshot), keeps per-sample
// values, and at the end writes estimates and functions into the Result
// (names in docs/analysis.md). It checkpoints with the runner so a
// resumed job gives the same bits.
//
// Errors: samples spaced by analysis_strain are treated as independent
// (n_eff = number of samples; we do not estimate their autocorrelation).
// Functions carry the standard error of the mean over samples, or, from a
// single sample, the spread over horizontal bands of the box. xi_v and
// xi_omega are fitted once, on the sample-averaged C(x) with those errors;
// the integral lengths are averaged over samples (docs/analysis.md).

#include <map>
#include <string>
#include <vector>

#include "common/binary_io.h"
#include "common/job_spec.h"
#include "common/result.h"
#include "worker/geometry/configuration.h"

namespace rheo {

class MicrostructureAccumulator {
 public:
  explicit MicrostructureAccumulator(const JobSpec& job);

  // True when the job asked for at least one microstructure group; the runner
  // may skip building configurations otherwise.
  bool active() const;

  // Runs the requested groups on one configuration and accumulates. Throws
  // std::invalid_argument (analysis/configuration_check.h) on a configuration
  // that cannot be analysed, before changing anything.
  void sample(const Configuration& c);
  int samples() const { return samples_; }

  // Writes observables, functions and notes (nothing heavy) into the result.
  void finish(Result& r) const;

  // The last sampled configuration (the snapshot group); nullptr if none.
  const Configuration* last_configuration() const;

  void save(BlobWriter& w) const;
  // Throws std::runtime_error on a blob that does not match this job's groups.
  void load(BlobReader& r);

 private:
  bool correlations_ = false, connectivity_ = false, loops_ = false, snapshot_ = false;
  int samples_ = 0;
  // Scalar series, one value per sample, by observable name.
  std::map<std::string, std::vector<double>> series_;
  // Functions: per-bin sums over samples of the value and its square, and the
  // single-sample errors of the first sample (used when only one exists).
  struct FunctionSums {
    std::vector<double> x, sum, sum2, err_first;
    std::vector<double> samples;  // per bin: samples in which it held pairs
    std::vector<double> count;    // per bin: pairs (or particles) over all samples
    double bin_width = 0.0;
  };
  std::map<std::string, FunctionSums> functions_;
  std::map<std::string, std::string> notes_;
  bool has_last_ = false;
  Configuration last_;

  void add_scalar(const std::string& name, double v) { series_[name].push_back(v); }
  void add_function(const std::string& name, const std::vector<double>& x, const std::vector<double>& value,
                    const std::vector<double>& err, const std::vector<double>& count);
};

// Writes PREFIX.xyz (extended XYZ, docs/analysis.md), PREFIX.contacts.dat
// (i j fn ft sliding), PREFIX.png and PREFIX.svg (the paper's Figs. 10-11:
// disks coloured by rotation, contacts as lines, non-affine velocities as
// arrows). Throws std::runtime_error naming the file on I/O failure.
void write_snapshot(const Configuration& c, const std::string& prefix);

}  // namespace rheo
