#pragma once
// Minimum and maximum value over bricks of 8^3 cells, for empty-space
// skipping: a ray crossing a brick whose value range the transfer function
// maps to zero opacity (or that cannot raise a maximum, or holds no iso-value
// crossing) jumps to the brick's exit. A brick's range covers every voxel its
// cells' trilinear interpolation touches, one layer beyond the brick itself.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "volume/volume_grid.h"

namespace deflect {

class BrickMap {
 public:
  static constexpr int kShift = 3;
  static constexpr int kBrick = 1 << kShift;

  explicit BrickMap(const VolumeGrid& grid);

  const std::array<int, 3>& bricks() const { return bricks_; }
  std::size_t count() const { return min_.size(); }
  // The brick holding index-space point (x, y, z) of the extent, as brick coordinates and as an index.
  std::array<int, 3> brick_coords(float x, float y, float z) const {
    return {std::min(static_cast<int>(x) >> kShift, bricks_[0] - 1), std::min(static_cast<int>(y) >> kShift, bricks_[1] - 1),
            std::min(static_cast<int>(z) >> kShift, bricks_[2] - 1)};
  }
  std::size_t brick_index(const std::array<int, 3>& c) const {
    return static_cast<std::size_t>(c[0]) +
           static_cast<std::size_t>(bricks_[0]) * (static_cast<std::size_t>(c[1]) + static_cast<std::size_t>(bricks_[1]) * c[2]);
  }
  std::size_t brick_of(float x, float y, float z) const { return brick_index(brick_coords(x, y, z)); }
  // Whether brick c lies a voxel or more inside the grid's faces: samples
  // marched through it stray from it by float rounding only, so none needs
  // clamping into the grid.
  bool interior(const std::array<int, 3>& c) const {
    return c[0] >= 1 && c[1] >= 1 && c[2] >= 1 && c[0] <= interior_hi_[0] && c[1] <= interior_hi_[1] &&
           c[2] <= interior_hi_[2];
  }
  // The index-space corner of brick b (its cells span kBrick voxels from there).
  std::array<int, 3> brick_origin(std::size_t b) const {
    const auto nx = static_cast<std::size_t>(bricks_[0]), ny = static_cast<std::size_t>(bricks_[1]);
    return {static_cast<int>(b % nx) << kShift, static_cast<int>((b / nx) % ny) << kShift,
            static_cast<int>(b / (nx * ny)) << kShift};
  }
  float min(std::size_t b) const { return min_[b]; }
  float max(std::size_t b) const { return max_[b]; }

 private:
  std::array<int, 3> bricks_{};
  std::array<int, 3> interior_hi_{};  // per axis, the last brick ending a voxel or more before the far face
  std::vector<float> min_, max_;
};

}  // namespace deflect
