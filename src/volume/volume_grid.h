#pragma once
// A scalar volume on a regular grid: voxel centres at integer indices (i, j, k),
// an affine map from index space to world space (millimetres for medical data),
// trilinear reconstruction between the centres. Values are kept as float
// whatever the file stored, with any scaling (NIfTI scl_slope/scl_inter)
// applied, so the renderer has a single sampling path. (16-bit storage was
// tried: it halves memory but gained no speed, and float data lost exactness.)
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/vec.h"

namespace deflect {

// x_world = linear * x_index + offset.
struct Affine3 {
  Mat3 linear = Mat3::identity();
  Vec3 offset{};

  Vec3 apply(const Vec3& p) const { return linear * p + offset; }
  Vec3 apply_direction(const Vec3& d) const { return linear * d; }
  double determinant() const;
  // Throws std::invalid_argument when the linear part is singular.
  Affine3 inverse() const;
};

using GridSize = std::array<std::int64_t, 3>;

class VolumeGrid {
 public:
  // `values` holds size[0]*size[1]*size[2] values, i fastest; every side >= 2.
  VolumeGrid(GridSize size, std::vector<float> values, const Affine3& index_to_world);

  const GridSize& size() const { return size_; }
  std::size_t voxel_count() const { return values_.size(); }
  const std::vector<float>& values() const { return values_; }  // i fastest
  const Affine3& index_to_world() const { return index_to_world_; }
  const Affine3& world_to_index() const { return world_to_index_; }
  float min_value() const { return min_; }
  float max_value() const { return max_; }
  // The world length of "one voxel": the cube root of a voxel's world volume.
  // Steps and opacities are measured in it, the same in every direction.
  double voxel_length() const { return voxel_length_; }
  // The region trilinear reconstruction covers, in index space: [0, n - 1] per axis.
  Vec3 index_extent() const {
    return {{static_cast<double>(size_[0] - 1), static_cast<double>(size_[1] - 1),
             static_cast<double>(size_[2] - 1)}};
  }

  float at(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return values_[static_cast<std::size_t>(i + size_[0] * (j + size_[1] * k))];
  }

  // Trilinear value at index-space point (x, y, z), which must lie in the extent.
  // Float arithmetic: this is the renderer's innermost loop.
  float sample(float x, float y, float z) const {
    const int i = std::min(static_cast<int>(x), last_cell_[0]);
    const int j = std::min(static_cast<int>(y), last_cell_[1]);
    const int k = std::min(static_cast<int>(z), last_cell_[2]);
    const float fx = x - static_cast<float>(i), fy = y - static_cast<float>(j), fz = z - static_cast<float>(k);
    const float* p = values_.data() + (static_cast<std::ptrdiff_t>(i) + stride_y_ * j + stride_z_ * k);
    const auto v = [&](std::ptrdiff_t o) { return p[o]; };
    const std::ptrdiff_t sy = stride_y_, sz = stride_z_;
    const float c00 = v(0) + fx * (v(1) - v(0));
    const float c10 = v(sy) + fx * (v(sy + 1) - v(sy));
    const float c01 = v(sz) + fx * (v(sz + 1) - v(sz));
    const float c11 = v(sy + sz) + fx * (v(sy + sz + 1) - v(sy + sz));
    const float c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
    return c0 + fz * (c1 - c0);
  }
  float sample(const Vec3& index_point) const {
    return sample(static_cast<float>(index_point[0]), static_cast<float>(index_point[1]),
                  static_cast<float>(index_point[2]));
  }

  // Gradient in index space by central differences of the trilinear field over
  // one voxel (one-sided at the border): smooth across cells, unlike the
  // piecewise-constant derivative of a single cell.
  Vec3 index_gradient(const Vec3& p) const;
  // Gradient in world space: grad_world = A^-T grad_index for x = A i + o.
  Vec3 world_gradient(const Vec3& index_point) const {
    return world_to_index_.linear.transposed() * index_gradient(index_point);
  }

 private:
  GridSize size_;
  std::vector<float> values_;
  Affine3 index_to_world_, world_to_index_;
  float min_ = 0, max_ = 0;
  double voxel_length_ = 1;
  std::ptrdiff_t stride_y_ = 0, stride_z_ = 0;
  std::array<int, 3> last_cell_{};  // n - 2: the cell the far face belongs to
};

}  // namespace deflect
