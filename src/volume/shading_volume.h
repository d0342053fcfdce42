#pragma once
// What a shaded dvr sample reads: the value and the world-space gradient
// (central differences at the voxels, one-sided at the border) of every voxel,
// packed as four floats, so one trilinear interpolation of 8 corners in
// 4-wide vectors gives all four. Shading was most of a shaded frame's cost;
// this fetches what six finite-difference samples did at a fraction of the
// arithmetic. (16-bit fixed point halves the memory, but baseline x86-64 has
// no packed int16-to-float conversion, and the scalar conversions cost more
// than the bandwidth saved.)
#include <algorithm>
#include <cstdint>
#include <vector>

#include "volume/huge_page_allocator.h"
#include "volume/volume_grid.h"

namespace deflect {

class ShadingVolume {
 public:
  // GCC/Clang vector extensions: portable SIMD without intrinsics headers.
  using Float4 = float __attribute__((vector_size(16)));

  explicit ShadingVolume(const VolumeGrid& grid);

  // Asks the cache for the corners a later sample at (x, y, z) will read: a ray
  // crosses a new row of voxels almost every sample, in a pattern the hardware
  // prefetcher does not follow. Any point is allowed (clamped here).
  void prefetch(float x, float y, float z) const {
    const int i = std::clamp(static_cast<int>(x), 0, last_cell_[0]);
    const int j = std::clamp(static_cast<int>(y), 0, last_cell_[1]);
    const int k = std::clamp(static_cast<int>(z), 0, last_cell_[2]);
    const Float4* p = data_.data() + (static_cast<std::ptrdiff_t>(i) + stride_y_ * j + stride_z_ * k);
    __builtin_prefetch(p);
    __builtin_prefetch(p + stride_y_);
    __builtin_prefetch(p + stride_z_);
    __builtin_prefetch(p + stride_y_ + stride_z_);
  }

  // (value, dV/dx, dV/dy, dV/dz) at index-space point (x, y, z) of the extent.
  Float4 sample(float x, float y, float z) const {
    const int i = std::min(static_cast<int>(x), last_cell_[0]);
    const int j = std::min(static_cast<int>(y), last_cell_[1]);
    const int k = std::min(static_cast<int>(z), last_cell_[2]);
    const float fx = x - static_cast<float>(i), fy = y - static_cast<float>(j), fz = z - static_cast<float>(k);
    const Float4* p = data_.data() + (static_cast<std::ptrdiff_t>(i) + stride_y_ * j + stride_z_ * k);
    const auto at = [&](std::ptrdiff_t o) { return p[o]; };
    const std::ptrdiff_t sy = stride_y_, sz = stride_z_;
    const Float4 c00 = at(0) + fx * (at(1) - at(0));
    const Float4 c10 = at(sy) + fx * (at(sy + 1) - at(sy));
    const Float4 c01 = at(sz) + fx * (at(sz + 1) - at(sz));
    const Float4 c11 = at(sy + sz) + fx * (at(sy + sz + 1) - at(sy + sz));
    const Float4 c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
    return c0 + fz * (c1 - c0);
  }

 private:
  std::vector<Float4, HugePageAllocator<Float4>> data_;  // huge pages: see huge_page_allocator.h
  std::ptrdiff_t stride_y_ = 0, stride_z_ = 0;
  std::array<int, 3> last_cell_{};
};

}  // namespace deflect
