#pragma once
// Verlet half list with a skin, built from a cell list that is correct across
// the sheared Lees-Edwards boundary, with the contact histories (xi) stored
// per listed pair and carried across rebuilds and spatial sorts by particle id.
//
// Rebuild criterion (rigorous under shear; docs/model.md): with D_i the
// non-affine displacement integral of u_i dt since the last build, a pair's
// separation changes by at most |D_i| + |D_j| + (strain since build) * max|dy|,
// and a pair that can come into contact has |dy| <= 2 R_max + 2 skin while
// 2 max|D| <= skin. So the list stays complete as long as
//   2 max|D| + delta_strain * (2 R_max + 2 skin) <= skin.

#include <cstdint>
#include <vector>

#include "worker/engine/state.h"
#include "worker/geometry/lees_edwards.h"

namespace rheo::engine {

class ThreadTeam;

// Particles per block of the parallel list build (fixed, so that the blocks
// do not depend on the thread count).
constexpr int kListBlock = 64;

// One tangential history keyed by the particle ids (a < b).
struct PairHistory {
  std::int32_t a = 0, b = 0;
  double xi = 0.0;
};

class NeighborList {
 public:
  NeighborList() = default;
  NeighborList(double skin, double r_max) : skin_(skin), r_max_(r_max) {}

  double skin() const { return skin_; }
  double r_max() const { return r_max_; }

  // Rebuilds from the current positions. If `sort` is set, first reorders the
  // state's particle arrays by cell (ids travel along). Histories of listed
  // pairs are kept, matched by id. With a team, the partner search, the
  // history look-up and the owner index run over blocks of kListBlock
  // particles split over its threads; the list is the same for every split.
  void build(State& s, bool sort, ThreadTeam* team = nullptr);
  // Forgets all histories (a fresh start after preparation).
  void clear_histories();

  // The criterion above, from max|D|^2 over particles and the current strain.
  bool needs_rebuild(double max_disp2, double strain) const;

  int pairs() const { return static_cast<int>(partner.size()); }
  std::int64_t builds() const { return builds_; }
  double strain_at_build() const { return strain_at_build_; }

  std::vector<PairHistory> histories(const State& s) const;  // nonzero ones, sorted by (a, b)
  void set_histories(const State& s, const std::vector<PairHistory>& h);

  // CSR half list: particle i's partners j > i (in the current order) are
  // partner[start[i] .. start[i+1]), each with its history xi and the sliding
  // flag of the last force evaluation.
  std::vector<std::int32_t> start;
  std::vector<std::int32_t> partner;
  std::vector<double> xi;
  std::vector<std::uint8_t> sliding;
  // Derived from start/partner by index_pairs() (build() and the checkpoint
  // reader call it): the owner i of each listed pair, and for each particle j
  // the pairs that list it as partner, rev_pair[rev_start[j] .. rev_start[j+1]),
  // in ascending pair order. The force gather reads them.
  std::vector<std::int32_t> owner;
  std::vector<std::int32_t> rev_start, rev_pair;
  void index_pairs(ThreadTeam* team = nullptr);
  // Changes whenever index_pairs() runs (every build, every checkpoint read),
  // unique across lists of the process: what was derived from the pair
  // layout (the pair kernel's partner windows) is current while it holds.
  std::uint64_t layout_version() const { return layout_version_; }
  // Heap bytes of the build's scratch arrays (cells, history buckets).
  std::size_t scratch_bytes() const {
    std::size_t b = 0;
    for (const auto* v : {&cell_of_, &cell_start_, &cell_items_, &order_, &hist_start_, &hist_b_, &scratch_i_})
      b += v->capacity() * sizeof(std::int32_t);
    for (const auto* v : {&hist_xi_, &scratch_d_}) b += v->capacity() * sizeof(double);
    for (const auto& v : block_partner_) b += v.capacity() * sizeof(std::int32_t);
    return b;
  }
  // Non-affine displacement since the last build (reset by build()).
  std::vector<double> disp_x, disp_y;

  // Checkpoint access to the bookkeeping scalars.
  void set_bookkeeping(double strain_at_build, std::int64_t builds) {
    strain_at_build_ = strain_at_build;
    builds_ = builds;
  }

 private:
  void collect_histories(const State& s);
  void permute_by_cell(State& s);
  void fill_cells(const State& s);
  void find_partners(const State& s, const LeesEdwardsBox& box, int i, std::vector<std::int32_t>& out) const;

  double skin_ = 0.2;
  double r_max_ = kRadiusLarge;
  double strain_at_build_ = 0.0;
  std::int64_t builds_ = 0;
  std::uint64_t layout_version_ = 0;

  // Scratch, kept to avoid allocation once warmed up.
  int nc_ = 0;
  double cell_w_ = 0.0;
  std::vector<std::int32_t> cell_of_, cell_start_, cell_items_, order_;
  std::vector<std::int32_t> hist_start_, hist_b_;
  std::vector<double> hist_xi_, scratch_d_;
  std::vector<std::int32_t> scratch_i_;
  std::vector<std::vector<std::int32_t>> block_partner_;  // partners found per block of the build
};


// Calls f(i, j, k, dx, dy, r2, sum_r) for every listed pair k = (i, j) that
// overlaps (r2 < sum_r^2), with (dx, dy) the minimum image of r_i - r_j. The
// cold passes (measurement, stored energy, health, preparation) share this
// loop; the force loop keeps its own, since it also retires the histories of
// pairs that separated and is tuned per fast path.
template <class F>
void for_each_overlapping_pair(const State& s, const NeighborList& nl, F&& f) {
  const LeesEdwardsBox box(s.L, s.offset());
  for (int i = 0; i < s.size(); ++i)
    for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const int j = nl.partner[k];
      double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      minimum_image(box, dx, dy);
      const double sum_r = s.radius[i] + s.radius[j];
      const double r2 = dx * dx + dy * dy;
      if (r2 >= sum_r * sum_r) continue;
      f(i, j, k, dx, dy, r2, sum_r);
    }
}

}  // namespace rheo::engine
