#pragma once
// The checkpoint blob: a magic tag, a format version, a fingerprint of the job
// parameters the state depends on, then every array and scalar of the state
// and of the neighbour list (so the restored list, and with it the order of
// summation in the force loop, is the one that was saved), and the FNV-1a
// checksum of common/binary_io.h. Restore-and-continue reproduces the bits.

#include <cstdint>
#include <vector>

#include "common/blob.h"
#include "common/job_spec.h"
#include "worker/engine/neighbor_list.h"
#include "worker/engine/state.h"

namespace rheo::engine {

constexpr std::uint64_t kCheckpointMagic = 0x31544B504F454852ull;  // "RHEOPKT1" little-endian
constexpr std::uint32_t kCheckpointVersion = 3;  // 2: energy audit; 3: the list's skin

struct EngineSnapshot {
  State st;
  NeighborList nl;
  double slide_energy = 0.0;
  double dt = 0.0;
  std::vector<double> audit;  // Simulation::Impl::EnergyAudit, field by field
};

Blob write_checkpoint(const JobSpec& job, const State& st, const NeighborList& nl,
                                           double slide_energy, double dt, const std::vector<double>& audit);
// Throws std::runtime_error naming what is wrong: checksum, magic, version,
// or a job that does not match (n, phi, rate, model).
EngineSnapshot read_checkpoint(const JobSpec& job, const Blob& blob);

}  // namespace rheo::engine
