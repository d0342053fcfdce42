#include "volume/value_change_bound.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace deflect {
namespace {

using Steepest = std::array<std::vector<float>, 3>;  // per axis, per brick

// Within a cell the trilinear dV/di is a blend of the cell's four i-edge
// differences, so |dV/di| <= m_i, the largest such difference. The world
// gradient is A^T grad V (A: world to index), and over the box |dV/di| <= m_i
// its length peaks at a corner: the longest of A^T (+-m_x, +-m_y, +-m_z).
double corner_bound(const Mat3& a_transposed, float mx, float my, float mz) {
  double longest = 0;
  for (int corner = 0; corner < 4; ++corner) {  // the other four are these negated
    const Vec3 m{{mx, corner & 1 ? -my : my, corner & 2 ? -mz : mz}};
    longest = std::max(longest, length(a_transposed * m));
  }
  return longest;
}

// Each edge difference goes to the brick of its lower end. A cell's edges
// start in its own brick or, on the brick's far faces, in the next one.
Steepest edge_steepness(const VolumeGrid& grid, const BrickMap& bricks) {
  const GridSize n = grid.size();
  const float* v = grid.values().data();
  const std::size_t nx = static_cast<std::size_t>(n[0]), row_step = nx, slice_step = nx * static_cast<std::size_t>(n[1]);
  Steepest m;
  for (auto& axis : m) axis.assign(bricks.count(), 0.0f);
  for (std::int64_t k = 0; k < n[2]; ++k)
    for (std::int64_t j = 0; j < n[1]; ++j) {
      const float* row = v + static_cast<std::size_t>(k) * slice_step + static_cast<std::size_t>(j) * row_step;
      for (std::size_t i0 = 0; i0 < nx; i0 += BrickMap::kBrick) {
        const std::size_t i1 = std::min(nx, i0 + BrickMap::kBrick);
        const std::size_t b = bricks.brick_of(static_cast<float>(i0), static_cast<float>(j), static_cast<float>(k));
        float sx = 0, sy = 0, sz = 0;
        for (std::size_t i = i0; i < i1 && i + 1 < nx; ++i) sx = std::max(sx, std::abs(row[i + 1] - row[i]));
        if (j + 1 < n[1])
          for (std::size_t i = i0; i < i1; ++i) sy = std::max(sy, std::abs(row[i + row_step] - row[i]));
        if (k + 1 < n[2])
          for (std::size_t i = i0; i < i1; ++i) sz = std::max(sz, std::abs(row[i + slice_step] - row[i]));
        m[0][b] = std::max(m[0][b], sx), m[1][b] = std::max(m[1][b], sy), m[2][b] = std::max(m[2][b], sz);
      }
    }
  return m;
}

// Each brick takes the largest value of its 3 x 3 x 3 neighbourhood.
void dilate(std::vector<float>& values, const std::array<int, 3>& dims) {
  const std::size_t stride[3] = {1, static_cast<std::size_t>(dims[0]),
                                 static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1])};
  for (int a = 0; a < 3; ++a) {
    const std::vector<float> before = values;
    for (std::size_t b = 0; b < values.size(); ++b) {
      const int c = static_cast<int>((b / stride[a]) % static_cast<std::size_t>(dims[a]));
      if (c > 0) values[b] = std::max(values[b], before[b - stride[a]]);
      if (c + 1 < dims[a]) values[b] = std::max(values[b], before[b + stride[a]]);
    }
  }
}

}  // namespace

ValueChangeBound::ValueChangeBound(const VolumeGrid& grid, const BrickMap& bricks) {
  Steepest m = edge_steepness(grid, bricks);
  const Mat3& a = grid.world_to_index().linear;
  const Mat3 at = a.transposed();
  float global[3] = {0, 0, 0};
  for (int axis = 0; axis < 3; ++axis) {
    for (const float s : m[axis]) global[axis] = std::max(global[axis], s);
    dilate(m[axis], bricks.bricks());
  }
  global_ = corner_bound(at, global[0], global[1], global[2]);
  near_.resize(bricks.count());
  for (std::size_t b = 0; b < near_.size(); ++b)
    near_[b] = static_cast<float>(corner_bound(at, m[0][b], m[1][b], m[2][b]) * (1.0 + 1e-6));
  // A point q within d index units of p, in brick B: the cells on the way
  // start within d + 1 of p, so their edges lie in B's neighbours while
  // d + 1 <= a brick's width. |A| (Frobenius) bounds index units per world unit.
  double frobenius = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) frobenius += a(r, c) * a(r, c);
  near_reach_ = (BrickMap::kBrick - 1) / std::sqrt(frobenius);
}

}  // namespace deflect
