#include "worker/analysis/pair_search.h"

#include <algorithm>
#include <stdexcept>

namespace rheo::analysis {

namespace {

// Counting sort of particles into bins: start offsets and the order.
void bin_particles(const std::vector<int>& bin, int nbins, std::vector<int>& start,
                   std::vector<int>& order) {
  start.assign(nbins + 1, 0);
  for (int b : bin) ++start[b + 1];
  for (int b = 0; b < nbins; ++b) start[b + 1] += start[b];
  order.assign(bin.size(), 0);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int i = 0; i < static_cast<int>(bin.size()); ++i) order[fill[bin[i]]++] = i;
}

void wrapped_positions(const Configuration& c, const LeesEdwardsBox& box, std::vector<double>& x,
                       std::vector<double>& y) {
  if (!(c.L > 0.0)) throw std::invalid_argument("configuration: box side L must be > 0");
  x = c.x;
  y = c.y;
  for (std::size_t i = 0; i < x.size(); ++i) box.wrap(x[i], y[i]);
}

}  // namespace

CellGrid::CellGrid(const Configuration& c, double rc) : box_(LeesEdwardsBox::of(c)), rc_(rc) {
  wrapped_positions(c, box_, x_, y_);
  const int nc = static_cast<int>(std::floor(c.L / rc));
  // Fewer than 3 cells per side would let a window visit a cell twice.
  if (nc < 3) return;
  nc_ = nc;
  cw_ = c.L / nc;
  const int n = c.size();
  cx_.resize(n);
  cy_.resize(n);
  std::vector<int> cell(n);
  for (int i = 0; i < n; ++i) {
    cx_[i] = std::min(nc - 1, static_cast<int>(x_[i] / cw_));
    cy_[i] = std::min(nc - 1, static_cast<int>(y_[i] / cw_));
    cell[i] = cy_[i] * nc + cx_[i];
  }
  bin_particles(cell, nc * nc, cell_start_, order_);
}

LayerRows::LayerRows(const Configuration& c, double half_height)
    : box_(LeesEdwardsBox::of(c)), h_(half_height) {
  wrapped_positions(c, box_, x_, y_);
  const int nr = static_cast<int>(std::floor(c.L / half_height));
  if (nr < 3) return;
  nr_ = nr;
  const double rh = c.L / nr;
  const int n = c.size();
  row_.resize(n);
  for (int i = 0; i < n; ++i) row_[i] = std::min(nr - 1, static_cast<int>(y_[i] / rh));
  bin_particles(row_, nr, row_start_, order_);
}

}  // namespace rheo::analysis
