#include "core/occupancy_grid.h"

#include <algorithm>
#include <cmath>

namespace deflect {

OccupancyGrid::OccupancyGrid(const Vec3& lo, const Vec3& hi, double cell, int max_cells_per_axis)
    : lo_(lo), hi_(hi) {
  for (int a = 0; a < 3; ++a) {
    const double extent = hi[a] - lo[a];
    const double wanted = cell > 0 ? std::ceil(extent / cell) : 1.0;
    n_[a] = wanted >= max_cells_per_axis ? max_cells_per_axis : wanted >= 1 ? static_cast<int>(wanted) : 1;
    // A flat region is one cell thick: every coordinate maps to cell 0.
    inv_size_[a] = extent > 0 ? n_[a] / extent : 0.0;
  }
  marks_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2], 0);
}

void OccupancyGrid::mark(const Vec3& lo, const Vec3& hi) {
  int from[3], to[3];
  for (int a = 0; a < 3; ++a) {
    double l = lo[a], h = hi[a];
    // A box with a NaN side could be anywhere along that axis.
    if (std::isnan(l) || std::isnan(h)) l = lo_[a], h = hi_[a];
    if (l > h || h < lo_[a] || l > hi_[a]) return;  // empty, or outside the region: touches no cell
    from[a] = index(l, a), to[a] = index(h, a);
  }
  for (int i = from[0]; i <= to[0]; ++i)
    for (int j = from[1]; j <= to[1]; ++j)
      for (int k = from[2]; k <= to[2]; ++k) marks_[(static_cast<std::size_t>(i) * n_[1] + j) * n_[2] + k] = 1;
}

void OccupancyGrid::seal() {
  prefix_.assign(static_cast<std::size_t>(n_[0] + 1) * (n_[1] + 1) * (n_[2] + 1), 0);
  marked_ = 0;
  // Inclusion-exclusion over the three lower neighbours. Unsigned arithmetic
  // wraps, but every entry and every box count is a true count below 2^32.
  for (int i = 0; i < n_[0]; ++i)
    for (int j = 0; j < n_[1]; ++j)
      for (int k = 0; k < n_[2]; ++k) {
        const std::uint32_t m = marks_[(static_cast<std::size_t>(i) * n_[1] + j) * n_[2] + k];
        marked_ += m;
        prefix_[flat(i + 1, j + 1, k + 1)] = m + prefix_[flat(i, j + 1, k + 1)] + prefix_[flat(i + 1, j, k + 1)] +
                                             prefix_[flat(i + 1, j + 1, k)] - prefix_[flat(i, j, k + 1)] -
                                             prefix_[flat(i, j + 1, k)] - prefix_[flat(i + 1, j, k)] +
                                             prefix_[flat(i, j, k)];
      }
  marks_.clear();
  marks_.shrink_to_fit();
}

}  // namespace deflect
