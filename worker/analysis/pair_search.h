#pragma once
// Pair searches for the analysis, with Lees-Edwards minimum image:
//  - CellGrid::for_each_pair_within(rc, f): every pair closer than rc, from a
//    cell grid of side >= rc (each particle looks at 3 rows x 3 cells; across
//    the y boundary the window in x is moved by the offset). O(N).
//  - LayerRows::for_each_pair_in_layer(h, f): every pair with |dy| < h (any
//    dx), from rows of height >= h. O(N * row population).
// The callback gets f(i, j, dx, dy) with i < j and (dx, dy) = r_i - r_j
// (minimum image). Visiting order is fixed, so sums are deterministic.

#include <cmath>
#include <vector>

#include "worker/geometry/configuration.h"
#include "worker/geometry/lees_edwards.h"

namespace rheo::analysis {

class CellGrid {
 public:
  CellGrid(const Configuration& c, double rc);

  template <class F>
  void for_each_pair_within(F&& f) const;

 private:
  LeesEdwardsBox box_;
  double rc_ = 0.0, cw_ = 0.0;
  int nc_ = 0;                      // cells per side; 0: fall back to all pairs
  std::vector<double> x_, y_;       // wrapped positions
  std::vector<int> cell_start_;     // nc*nc + 1 offsets into order_
  std::vector<int> order_;          // particles sorted by cell
  std::vector<int> cx_, cy_;
};

class LayerRows {
 public:
  LayerRows(const Configuration& c, double half_height);

  template <class F>
  void for_each_pair_in_layer(F&& f) const;

 private:
  LeesEdwardsBox box_;
  double h_ = 0.0;
  int nr_ = 0;  // rows; 0: fall back to all pairs
  std::vector<double> x_, y_;
  std::vector<int> row_start_, order_, row_;
};

// ---- implementation of the templates ----

template <class F>
void CellGrid::for_each_pair_within(F&& f) const {
  const int n = static_cast<int>(x_.size());
  if (nc_ == 0) {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        double dx = x_[i] - x_[j], dy = y_[i] - y_[j];
        box_.minimum_image_in_box(dx, dy);
        if (dx * dx + dy * dy < rc_ * rc_) f(i, j, dx, dy);
      }
    return;
  }
  const double rc2 = rc_ * rc_;
  for (int i = 0; i < n; ++i) {
    for (int drow = -1; drow <= 1; ++drow) {
      int row = cy_[i] + drow;
      // Images across the y boundary sit shifted by +-offset in x.
      double shift = 0.0;
      if (row == nc_) { row = 0; shift = box_.offset; }
      if (row == -1) { row = nc_ - 1; shift = -box_.offset; }
      const double lo = x_[i] - shift - rc_, hi = x_[i] - shift + rc_;
      const int c0 = static_cast<int>(std::floor(lo / cw_));
      const int c1 = static_cast<int>(std::floor(hi / cw_));
      for (int cc = c0; cc <= c1; ++cc) {
        const int col = ((cc % nc_) + nc_) % nc_;
        const int cell = row * nc_ + col;
        for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
          const int j = order_[k];
          if (j <= i) continue;
          double dx = x_[i] - x_[j], dy = y_[i] - y_[j];
          box_.minimum_image_in_box(dx, dy);
          if (dx * dx + dy * dy < rc2) f(i, j, dx, dy);
        }
      }
    }
  }
}

template <class F>
void LayerRows::for_each_pair_in_layer(F&& f) const {
  const int n = static_cast<int>(x_.size());
  if (nr_ == 0) {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        double dx = x_[i] - x_[j], dy = y_[i] - y_[j];
        box_.minimum_image_in_box(dx, dy);
        if (std::abs(dy) < h_) f(i, j, dx, dy);
      }
    return;
  }
  for (int i = 0; i < n; ++i) {
    for (int drow = -1; drow <= 1; ++drow) {
      const int row = ((row_[i] + drow) % nr_ + nr_) % nr_;
      for (int k = row_start_[row]; k < row_start_[row + 1]; ++k) {
        const int j = order_[k];
        if (j <= i) continue;
        double dx = x_[i] - x_[j], dy = y_[i] - y_[j];
        box_.minimum_image_in_box(dx, dy);
        if (std::abs(dy) < h_) f(i, j, dx, dy);
      }
    }
  }
}

}  // namespace rheo::analysis
