#include "volume/volume_grid.h"

#include <limits>
#include <stdexcept>

namespace deflect {

double Affine3::determinant() const {
  const Mat3& m = linear;
  return m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
         m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
}

Affine3 Affine3::inverse() const {
  const double det = determinant();
  // Relative to the matrix's scale, so millimetre and metre grids are judged alike.
  double scale = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) scale = std::max(scale, std::abs(linear(r, c)));
  if (!(std::abs(det) > 1e-12 * scale * scale * scale) || !std::isfinite(det))
    throw std::invalid_argument(
        std::isfinite(det) ? "the voxel-to-world matrix is singular or too badly conditioned to invert (its columns, "
                             "the voxel axes, are parallel or differ in length by a factor of a million or more)"
                           : "the voxel-to-world matrix is too large to invert (its spacing or axes overflow)");
  const Mat3& m = linear;
  Affine3 inv;
  inv.linear(0, 0) = (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) / det;
  inv.linear(0, 1) = (m(0, 2) * m(2, 1) - m(0, 1) * m(2, 2)) / det;
  inv.linear(0, 2) = (m(0, 1) * m(1, 2) - m(0, 2) * m(1, 1)) / det;
  inv.linear(1, 0) = (m(1, 2) * m(2, 0) - m(1, 0) * m(2, 2)) / det;
  inv.linear(1, 1) = (m(0, 0) * m(2, 2) - m(0, 2) * m(2, 0)) / det;
  inv.linear(1, 2) = (m(0, 2) * m(1, 0) - m(0, 0) * m(1, 2)) / det;
  inv.linear(2, 0) = (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0)) / det;
  inv.linear(2, 1) = (m(0, 1) * m(2, 0) - m(0, 0) * m(2, 1)) / det;
  inv.linear(2, 2) = (m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0)) / det;
  inv.offset = -(inv.linear * offset);
  return inv;
}

VolumeGrid::VolumeGrid(GridSize size, std::vector<float> values, const Affine3& index_to_world)
    : size_(size), values_(std::move(values)), index_to_world_(index_to_world) {
  for (std::int64_t n : size_)
    if (n < 2 || n > std::numeric_limits<int>::max()) throw std::invalid_argument("every side needs 2 or more voxels");
  if (static_cast<std::uint64_t>(size_[0]) * static_cast<std::uint64_t>(size_[1]) *
          static_cast<std::uint64_t>(size_[2]) !=
      values_.size())
    throw std::invalid_argument("the voxel count does not match the grid size");
  world_to_index_ = index_to_world_.inverse();
  voxel_length_ = std::cbrt(std::abs(index_to_world_.determinant()));
  stride_y_ = static_cast<std::ptrdiff_t>(size_[0]);
  stride_z_ = static_cast<std::ptrdiff_t>(size_[0] * size_[1]);
  for (int a = 0; a < 3; ++a) last_cell_[a] = static_cast<int>(size_[a] - 2);
  min_ = std::numeric_limits<float>::infinity();
  max_ = -min_;
  for (float v : values_) {
    min_ = std::min(min_, v);
    max_ = std::max(max_, v);
  }
}

Vec3 VolumeGrid::index_gradient(const Vec3& p) const {
  const Vec3 extent = index_extent();
  Vec3 g;
  for (int a = 0; a < 3; ++a) {
    Vec3 lo = p, hi = p;
    lo[a] = std::max(0.0, p[a] - 1.0);
    hi[a] = std::min(extent[a], p[a] + 1.0);
    g[a] = (sample(hi) - sample(lo)) / (hi[a] - lo[a]);
  }
  return g;
}

}  // namespace deflect
