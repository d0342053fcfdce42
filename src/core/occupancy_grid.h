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
  bool contains(const Vec3& lo, const Vec3& hi) const;
  // Whether a marked cell touches [lo, hi], a box contains() accepted.
  bool any_marked(const Vec3& lo, const Vec3& hi) const;

  const Vec3& lo() const { return lo_; }
  const Vec3& hi() const { return hi_; }
  int cells(int axis) const { return n_[axis]; }
  std::size_t marked_cells() const { return marked_; }

 private:
  int index(double x, int axis) const;
  std::size_t flat(int i, int j, int k) const;  // into the table, (n + 1)^3 entries

  Vec3 lo_{}, hi_{};
  Vec3 inv_size_{};
  int n_[3] = {0, 0, 0};
  std::vector<std::uint8_t> marks_;     // per cell, until seal()
  std::vector<std::uint32_t> prefix_;   // marked cells in [0, i) x [0, j) x [0, k)
  std::size_t marked_ = 0;
};

}  // namespace deflect
