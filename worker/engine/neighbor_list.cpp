#include "worker/engine/neighbor_list.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "worker/engine/thread_team.h"
#include "worker/geometry/lees_edwards.h"

namespace rheo::engine {

bool NeighborList::needs_rebuild(double max_disp2, double strain) const {
  const double dstrain = std::fabs(strain - strain_at_build_);
  return 2.0 * std::sqrt(max_disp2) + dstrain * (2.0 * r_max_ + 2.0 * skin_) > skin_;
}

void NeighborList::clear_histories() {
  std::fill(xi.begin(), xi.end(), 0.0);
  std::fill(sliding.begin(), sliding.end(), 0);
}

// Buckets the nonzero histories by the smaller id (counting sort), so the
// new list can find each pair's history by scanning a short bucket.
void NeighborList::collect_histories(const State& s) {
  const int n = s.size();
  hist_start_.assign(static_cast<std::size_t>(n) + 1, 0);
  if (static_cast<int>(start.size()) != n + 1) {
    hist_b_.clear();
    hist_xi_.clear();
    return;
  }
  for (int i = 0; i < n; ++i)
    for (int k = start[i]; k < start[i + 1]; ++k)
      if (xi[k] != 0.0) ++hist_start_[std::min(s.id[i], s.id[partner[k]]) + 1];
  for (int a = 0; a < n; ++a) hist_start_[a + 1] += hist_start_[a];
  hist_b_.resize(static_cast<std::size_t>(hist_start_[n]));
  hist_xi_.resize(static_cast<std::size_t>(hist_start_[n]));
  scratch_i_.assign(hist_start_.begin(), hist_start_.end() - 1);  // fill cursors
  for (int i = 0; i < n; ++i)
    for (int k = start[i]; k < start[i + 1]; ++k) {
      if (xi[k] == 0.0) continue;
      const int a = std::min(s.id[i], s.id[partner[k]]);
      const int b = std::max(s.id[i], s.id[partner[k]]);
      const int slot = scratch_i_[a]++;
      hist_b_[slot] = b;
      hist_xi_[slot] = xi[k];
    }
}

void NeighborList::fill_cells(const State& s) {
  const int n = s.size();
  const double rl = 2.0 * r_max_ + skin_;
  nc_ = static_cast<int>(std::floor(s.L / rl));
  if (nc_ < 3) {  // box too small for a 3x3 stencil of distinct cells: all pairs
    nc_ = 0;
    return;
  }
  cell_w_ = s.L / nc_;
  const double inv_w = 1.0 / cell_w_;
  cell_of_.resize(static_cast<std::size_t>(n));
  cell_start_.assign(static_cast<std::size_t>(nc_) * nc_ + 1, 0);
  for (int i = 0; i < n; ++i) {
    const int cx = std::min(nc_ - 1, std::max(0, static_cast<int>(s.x[i] * inv_w)));
    const int cy = std::min(nc_ - 1, std::max(0, static_cast<int>(s.y[i] * inv_w)));
    cell_of_[i] = cy * nc_ + cx;
    ++cell_start_[cell_of_[i] + 1];
  }
  for (int c = 0; c < nc_ * nc_; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(static_cast<std::size_t>(n));
  scratch_i_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < n; ++i) cell_items_[scratch_i_[cell_of_[i]]++] = i;  // stable: i ascending
}

// Reorders every per-particle array into cell order (rows of cells, then
// columns, particles within a cell in their old order), so that neighbours
// sit close in memory.
void NeighborList::permute_by_cell(State& s) {
  if (nc_ == 0) return;
  const int n = s.size();
  order_.assign(cell_items_.begin(), cell_items_.end());  // new index -> old index
  scratch_d_.resize(static_cast<std::size_t>(n));
  for (auto* v : s.double_arrays()) {
    for (int k = 0; k < n; ++k) scratch_d_[k] = (*v)[order_[k]];
    v->swap(scratch_d_);
  }
  scratch_i_.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) scratch_i_[k] = s.id[order_[k]];
  s.id.swap(scratch_i_);
  for (auto* v : {&disp_x, &disp_y})
    if (static_cast<int>(v->size()) == n) {
      for (int k = 0; k < n; ++k) scratch_d_[k] = (*v)[order_[k]];
      v->swap(scratch_d_);
    }
}

namespace {

// f(begin, end) over [0, count) blocks: split over the team when there is
// one, else on the calling thread. Every block writes only its own outputs,
// so the result does not depend on the split.
template <class F>
void for_blocks(ThreadTeam* team, int count, F&& f) {
  if (team != nullptr)
    team->parallel_for(count, [&f](int b, int e) { f(b, e); });
  else
    f(0, count);
}

}  // namespace

// Particle i's partners j > i within the pair cutoff, appended to `out` in
// ascending order.
void NeighborList::find_partners(const State& s, const LeesEdwardsBox& box, int i,
                                 std::vector<std::int32_t>& out) const {
  const std::size_t first = out.size();
  const double rl = 2.0 * r_max_ + skin_;
  auto consider = [&](int j) {
    if (j <= i) return;
    double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
    minimum_image(box, dx, dy);
    const double cut = s.radius[i] + s.radius[j] + skin_;
    if (dx * dx + dy * dy < cut * cut) out.push_back(j);
  };
  if (nc_ == 0) {
    for (int j = i + 1; j < s.size(); ++j) consider(j);
    return;
  }
  const int cy = cell_of_[i] / nc_;
  for (int drow = -1; drow <= 1; ++drow) {
    int row = cy + drow;
    // j's image across the y boundary sits at x_j +- s: search the x
    // range of cells that image can come from (one extra cell in x).
    double shift = 0.0;
    if (row >= nc_) {
      row -= nc_;
      shift = -box.offset;
    } else if (row < 0) {
      row += nc_;
      shift = box.offset;
    }
    const int lo = static_cast<int>(std::floor((s.x[i] - rl + shift) / cell_w_));
    const int hi = static_cast<int>(std::floor((s.x[i] + rl + shift) / cell_w_));
    // One modulo per row, then a wrapped increment (a division per cell
    // was a tenth of the build).
    int col = lo % nc_;
    if (col < 0) col += nc_;
    for (int c = lo; c <= hi; ++c) {
      const int cell = row * nc_ + col;
      for (int q = cell_start_[cell]; q < cell_start_[cell + 1]; ++q) consider(cell_items_[q]);
      if (++col == nc_) col = 0;
    }
  }
  // Within particle i's row the stencil visits cells in x order, which
  // differs between particles; sort partners so the list (and the order
  // of summation) depends only on the positions and the order.
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
}

void NeighborList::build(State& s, bool sort, ThreadTeam* team) {
  const int n = s.size();
  collect_histories(s);
  fill_cells(s);
  if (sort && nc_ > 0) {
    permute_by_cell(s);
    fill_cells(s);
  }
  const LeesEdwardsBox box(s.L, s.offset());

  // About 2.4 pairs per particle at skin 0.2; 4 per particle leaves room for
  // the pair count to fluctuate without reallocating in the step.
  const std::size_t room = static_cast<std::size_t>(4 * n);
  for (auto* v : {&partner, &hist_b_}) if (v->capacity() < room) v->reserve(room);
  for (auto* v : {&xi, &hist_xi_}) if (v->capacity() < room) v->reserve(room);
  if (sliding.capacity() < room) sliding.reserve(room);
  for (auto* v : {&owner, &rev_pair}) if (v->capacity() < room) v->reserve(room);
  start.resize(static_cast<std::size_t>(n) + 1);
  const int nb = (n + kListBlock - 1) / kListBlock;
  if (static_cast<int>(block_partner_.size()) < nb) block_partner_.resize(static_cast<std::size_t>(nb));

  // 1. Each block of particles finds its partners into its own buffer and
  //    writes its particles' pair counts to start[i + 1].
  for_blocks(team, nb, [&](int b0, int b1) {
    for (int b = b0; b < b1; ++b) {
      auto& out = block_partner_[b];
      if (out.capacity() < 4 * kListBlock) out.reserve(4 * kListBlock);
      out.clear();
      const int i1 = std::min(n, (b + 1) * kListBlock);
      for (int i = b * kListBlock; i < i1; ++i) {
        const std::size_t before = out.size();
        find_partners(s, box, i, out);
        start[i + 1] = static_cast<std::int32_t>(out.size() - before);
      }
    }
  });
  start[0] = 0;
  for (int i = 0; i < n; ++i) start[i + 1] += start[i];
  const std::size_t pairs = static_cast<std::size_t>(start[n]);
  partner.resize(pairs);
  xi.resize(pairs);
  sliding.resize(pairs);

  // 2. Each block copies its partners into place and finds their histories.
  for_blocks(team, nb, [&](int b0, int b1) {
    for (int b = b0; b < b1; ++b) {
      const int i0 = b * kListBlock, i1 = std::min(n, (b + 1) * kListBlock);
      std::copy(block_partner_[b].begin(), block_partner_[b].end(), partner.begin() + start[i0]);
      std::fill(xi.begin() + start[i0], xi.begin() + start[i1], 0.0);
      std::fill(sliding.begin() + start[i0], sliding.begin() + start[i1], std::uint8_t{0});
      if (hist_b_.empty()) continue;
      for (int i = i0; i < i1; ++i)
        for (int k = start[i]; k < start[i + 1]; ++k) {
          const int a = std::min(s.id[i], s.id[partner[k]]);
          const int bb = std::max(s.id[i], s.id[partner[k]]);
          for (int q = hist_start_[a]; q < hist_start_[a + 1]; ++q)
            if (hist_b_[q] == bb) {
              xi[k] = hist_xi_[q];
              break;
            }
        }
    }
  });
  index_pairs(team);
  disp_x.assign(static_cast<std::size_t>(n), 0.0);
  disp_y.assign(static_cast<std::size_t>(n), 0.0);
  strain_at_build_ = s.strain;
  ++builds_;
}

void NeighborList::index_pairs(ThreadTeam* team) {
  const int n = static_cast<int>(start.size()) - 1;
  const std::size_t pairs = partner.size();
  owner.resize(pairs);
  for_blocks(team, (n + kListBlock - 1) / kListBlock, [&](int b0, int b1) {
    const int i1 = std::min(n, b1 * kListBlock);
    for (int i = b0 * kListBlock; i < i1; ++i)
      for (int k = start[i]; k < start[i + 1]; ++k) owner[k] = i;
  });
  rev_start.assign(static_cast<std::size_t>(n) + 1, 0);
  for (std::size_t k = 0; k < pairs; ++k) ++rev_start[partner[k] + 1];
  for (int j = 0; j < n; ++j) rev_start[j + 1] += rev_start[j];
  rev_pair.resize(pairs);
  scratch_i_.assign(rev_start.begin(), rev_start.end() - 1);  // fill cursors; k ascending
  for (std::size_t k = 0; k < pairs; ++k) rev_pair[scratch_i_[partner[k]]++] = static_cast<std::int32_t>(k);
  static std::atomic<std::uint64_t> versions{0};
  layout_version_ = ++versions;
}

std::vector<PairHistory> NeighborList::histories(const State& s) const {
  std::vector<PairHistory> h;
  for (int i = 0; i + 1 < static_cast<int>(start.size()); ++i)
    for (int k = start[i]; k < start[i + 1]; ++k)
      if (xi[k] != 0.0) {
        const int a = s.id[i], b = s.id[partner[k]];
        h.push_back({std::min(a, b), std::max(a, b), xi[k]});
      }
  std::sort(h.begin(), h.end(), [](const PairHistory& p, const PairHistory& q) {
    return p.a != q.a ? p.a < q.a : p.b < q.b;
  });
  return h;
}

void NeighborList::set_histories(const State& s, const std::vector<PairHistory>& h) {
  for (int i = 0; i + 1 < static_cast<int>(start.size()); ++i)
    for (int k = start[i]; k < start[i + 1]; ++k) {
      const int a = std::min(s.id[i], s.id[partner[k]]);
      const int b = std::max(s.id[i], s.id[partner[k]]);
      xi[k] = 0.0;
      for (const auto& p : h)
        if (p.a == a && p.b == b) xi[k] = p.xi;
    }
}

}  // namespace rheo::engine
