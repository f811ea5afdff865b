#include "worker/engine/checkpoint.h"

#include <stdexcept>
#include <string>

#include "common/binary_io.h"

namespace rheo::engine {
namespace {

// The job fields the saved trajectory depends on, in a fixed order. The skin
// enters as the job states it (0 for "auto", not a valid explicit skin); the
// list's own skin travels with the list below, so a resume with another dt
// (whose auto skin differs) keeps the list it was built with.
std::vector<double> fingerprint(const JobSpec& job) {
  return {static_cast<double>(job.n), job.phi,        job.rate,           job.model.mu,
          job.model.kn,               job.model.kt,   job.model.gamma_n,  job.model.zeta,
          job.numerics.skin.value_or(0.0), static_cast<double>(job.numerics.sort_interval)};
}
const char* const kFingerprintNames[] = {"n", "phi", "rate", "model.mu", "model.kn", "model.kt",
                                         "model.gamma_n", "model.zeta", "numerics.skin",
                                         "numerics.sort_interval"};

}  // namespace

Blob write_checkpoint(const JobSpec& job, const State& st, const NeighborList& nl,
                                           double slide_energy, double dt, const std::vector<double>& audit) {
  BlobWriter w;
  w.put(kCheckpointMagic);
  w.put(kCheckpointVersion);
  w.put_vector(fingerprint(job));
  w.put(st.L);
  w.put(st.strain);
  w.put(st.rate);
  w.put(st.time);
  w.put(st.step);
  w.put(slide_energy);
  w.put(dt);
  for (const auto* v : {&st.x, &st.y, &st.ux, &st.uy, &st.omega, &st.fx, &st.fy, &st.torque, &st.radius})
    w.put_vector(*v);
  w.put_vector(st.id);
  w.put(nl.r_max());  // from the radii (from_configuration may bring larger ones)
  w.put(nl.skin());
  w.put(nl.strain_at_build());
  w.put(nl.builds());
  w.put_vector(nl.start);
  w.put_vector(nl.partner);
  w.put_vector(nl.xi);
  w.put_vector(nl.sliding);
  w.put_vector(nl.disp_x);
  w.put_vector(nl.disp_y);
  w.put_vector(audit);
  return w.finish();
}

EngineSnapshot read_checkpoint(const JobSpec& job, const Blob& blob) {
  BlobReader r(blob);  // verifies the checksum
  if (r.get<std::uint64_t>() != kCheckpointMagic) throw std::runtime_error("checkpoint: not an engine checkpoint (bad magic)");
  const auto version = r.get<std::uint32_t>();
  if (version != kCheckpointVersion)
    throw std::runtime_error("checkpoint: format version " + std::to_string(version) + ", this binary reads " +
                             std::to_string(kCheckpointVersion));
  const auto saved = r.get_vector<double>();
  const auto want = fingerprint(job);
  if (saved.size() != want.size()) throw std::runtime_error("checkpoint: job fingerprint has the wrong length");
  for (std::size_t k = 0; k < want.size(); ++k)
    if (saved[k] != want[k])
      throw std::runtime_error(std::string("checkpoint: saved for ") + kFingerprintNames[k] + " = " +
                               std::to_string(saved[k]) + ", job has " + std::to_string(want[k]));
  EngineSnapshot snap;
  State& st = snap.st;
  st.L = r.get<double>();
  st.strain = r.get<double>();
  st.rate = r.get<double>();
  st.time = r.get<double>();
  st.step = r.get<std::int64_t>();
  snap.slide_energy = r.get<double>();
  snap.dt = r.get<double>();
  for (auto* v : {&st.x, &st.y, &st.ux, &st.uy, &st.omega, &st.fx, &st.fy, &st.torque, &st.radius})
    *v = r.get_vector<double>();
  st.id = r.get_vector<std::int32_t>();
  const std::size_t n = static_cast<std::size_t>(job.n);
  for (const auto* v : {&st.x, &st.y, &st.ux, &st.uy, &st.omega, &st.fx, &st.fy, &st.torque, &st.radius})
    if (v->size() != n) throw std::runtime_error("checkpoint: particle array of the wrong length");
  if (st.id.size() != n) throw std::runtime_error("checkpoint: id array of the wrong length");
  st.mass.resize(n);
  st.inv_mass.resize(n);
  st.inv_inertia.resize(n);
  for (std::size_t i = 0; i < n; ++i) st.set_radius(static_cast<int>(i), st.radius[i]);

  NeighborList& nl = snap.nl;
  const double r_max = r.get<double>();
  const double skin = r.get<double>();
  if (!(skin > 0.0)) throw std::runtime_error("checkpoint: neighbour-list skin must be > 0");
  nl = NeighborList(skin, r_max);
  const double strain_at_build = r.get<double>();
  const auto builds = r.get<std::int64_t>();
  nl.set_bookkeeping(strain_at_build, builds);
  nl.start = r.get_vector<std::int32_t>();
  nl.partner = r.get_vector<std::int32_t>();
  nl.xi = r.get_vector<double>();
  nl.sliding = r.get_vector<std::uint8_t>();
  nl.disp_x = r.get_vector<double>();
  nl.disp_y = r.get_vector<double>();
  snap.audit = r.get_vector<double>();
  if (!r.at_end()) throw std::runtime_error("checkpoint: trailing bytes after the state");
  if (nl.start.size() != n + 1 || nl.disp_x.size() != n || nl.disp_y.size() != n ||
      nl.xi.size() != nl.partner.size() || nl.sliding.size() != nl.partner.size() ||
      static_cast<std::size_t>(nl.start[n]) != nl.partner.size())
    throw std::runtime_error("checkpoint: inconsistent neighbour list");
  for (auto j : nl.partner)
    if (j < 0 || static_cast<std::size_t>(j) >= n) throw std::runtime_error("checkpoint: neighbour index out of range");
  if (nl.start[0] != 0) throw std::runtime_error("checkpoint: inconsistent neighbour list");
  for (std::size_t i = 0; i < n; ++i)
    if (nl.start[i] > nl.start[i + 1]) throw std::runtime_error("checkpoint: inconsistent neighbour list");
  nl.index_pairs();  // derived arrays, not stored
  return snap;
}

}  // namespace rheo::engine
