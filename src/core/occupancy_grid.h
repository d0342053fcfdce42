#pragma once
// A conservative occupancy grid: a box region cut into cells, each cell marked
// if any of the boxes given to mark() touches it, with a summed-area table so
// that "does this query box touch a marked cell" costs eight lookups whatever
// its size. The tracer marks the boxes of what can be hit (a mesh's triangles,
// an analytic object's box), so curved stretches through the air between them
// are recognised as clear even inside an object's bounding box.
//
// Conservative by construction: a cell index is floor((x - lo) / size) clamped
// to the grid, computed the same way for marks and queries. It is monotone in
// x under rounding, so a query box that shares a point with a marked box shares
// that point's cell with it: any_marked() never answers false for such a query.
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/vec.h"

namespace deflect {

class OccupancyGrid {
 public:
  OccupancyGrid() = default;  // no region: contains() is false for every box
  // `region` cut into cells of edge about `cell` (at least one, at most
  // `max_cells_per_axis` along each axis).
  OccupancyGrid(const Vec3& lo, const Vec3& hi, double cell, int max_cells_per_axis);

  // Marks every cell the box [lo, hi] touches (the part inside the region).
  // Only before seal().
  void mark(const Vec3& lo, const Vec3& hi);
  // Builds the summed-area table; the grid answers queries from then on.
  void seal();

  // Whether the box [lo, hi] lies inside the region (false for NaN): only then
  // does any_marked() speak for everything that was marked.
  bool contains(const Vec3& lo, const Vec3& hi) const {
    if (prefix_.empty()) return false;
    for (int a = 0; a < 3; ++a)
      if (!(lo[a] >= lo_[a] && hi[a] <= hi_[a])) return false;
    return true;
  }
  // Whether a marked cell touches [lo, hi], a box contains() accepted.
  // (Inline: the flattener asks this for most trial chords.)
  bool any_marked(const Vec3& lo, const Vec3& hi) const {
    const int i0 = index(lo[0], 0), j0 = index(lo[1], 1), k0 = index(lo[2], 2);
    const int i1 = index(hi[0], 0) + 1, j1 = index(hi[1], 1) + 1, k1 = index(hi[2], 2) + 1;
    const std::uint32_t count = prefix_[flat(i1, j1, k1)] - prefix_[flat(i0, j1, k1)] - prefix_[flat(i1, j0, k1)] -
                                prefix_[flat(i1, j1, k0)] + prefix_[flat(i0, j0, k1)] + prefix_[flat(i0, j1, k0)] +
                                prefix_[flat(i1, j0, k0)] - prefix_[flat(i0, j0, k0)];
    return count != 0;
  }

  const Vec3& lo() const { return lo_; }
  const Vec3& hi() const { return hi_; }
  int cells(int axis) const { return n_[axis]; }
  std::size_t marked_cells() const { return marked_; }

 private:
  int index(double x, int axis) const {
    const double f = std::floor((x - lo_[axis]) * inv_size_[axis]);
    if (!(f > 0)) return 0;
    return f >= n_[axis] ? n_[axis] - 1 : static_cast<int>(f);
  }
  std::size_t flat(int i, int j, int k) const {  // into the table, (n + 1)^3 entries
    return (static_cast<std::size_t>(i) * (n_[1] + 1) + j) * (n_[2] + 1) + k;
  }

  Vec3 lo_{}, hi_{};
  Vec3 inv_size_{};
  int n_[3] = {0, 0, 0};
  std::vector<std::uint8_t> marks_;     // per cell, until seal()
  std::vector<std::uint32_t> prefix_;   // marked cells in [0, i) x [0, j) x [0, k)
  std::size_t marked_ = 0;
};

}  // namespace deflect
