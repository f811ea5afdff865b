#include "worker/run/microstructure.h"

#include <stdexcept>

namespace rheo {

MicrostructureAccumulator::MicrostructureAccumulator(const JobSpec& job)
    : correlations_(job.wants("correlations")),
      connectivity_(job.wants("connectivity")),
      loops_(job.wants("loops")),
      snapshot_(job.wants("snapshot")) {}

bool MicrostructureAccumulator::active() const {
  return correlations_ || connectivity_ || loops_ || snapshot_;
}

void MicrostructureAccumulator::sample(const Configuration& c) {
  ++samples_;
  if (snapshot_) {
    last_ = c;
    has_last_ = true;
  }
}

void MicrostructureAccumulator::finish(Result&) const {}

const Configuration* MicrostructureAccumulator::last_configuration() const {
  return has_last_ ? &last_ : nullptr;
}

void MicrostructureAccumulator::save(BlobWriter& w) const { w.put<int>(samples_); }

void MicrostructureAccumulator::load(BlobReader& r) { samples_ = r.get<int>(); }

void write_snapshot(const Configuration&, const std::string& prefix) {
  throw std::runtime_error("write_snapshot " + prefix + ": not implemented yet");
}

}  // namespace rheo
