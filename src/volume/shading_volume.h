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
#include <cmath>
#include <cstdint>
#include <vector>

#include "volume/float4.h"
#include "volume/huge_page_allocator.h"
#include "volume/volume_grid.h"

namespace deflect {

class ShadingVolume {
 public:
  using Float4 = deflect::Float4;

  explicit ShadingVolume(const VolumeGrid& grid);

  // (value, dV/dx, dV/dy, dV/dz) at index-space point (x, y, z) of the extent.
  Float4 sample(float x, float y, float z) const {
    const int i = std::min(static_cast<int>(x), last_cell_[0]);
    const int j = std::min(static_cast<int>(y), last_cell_[1]);
    const int k = std::min(static_cast<int>(z), last_cell_[2]);
    const float fx = x - static_cast<float>(i), fy = y - static_cast<float>(j), fz = z - static_cast<float>(k);
    // The corners' places: the sums of one byte offset per axis (see below).
    const std::ptrdiff_t x0 = offset_x_[i], x1 = offset_x_[i + 1];
    const std::ptrdiff_t y0 = offset_y_[j], y1 = offset_y_[j + 1];
    const std::ptrdiff_t z0 = offset_z_[k], z1 = offset_z_[k + 1];
    const char* d = reinterpret_cast<const char*>(data_.data());
    const auto at = [d](std::ptrdiff_t offset) { return *reinterpret_cast<const Float4*>(d + offset); };
    const Float4 c00 = at(x0 + y0 + z0) + fx * (at(x1 + y0 + z0) - at(x0 + y0 + z0));
    const Float4 c10 = at(x0 + y1 + z0) + fx * (at(x1 + y1 + z0) - at(x0 + y1 + z0));
    const Float4 c01 = at(x0 + y0 + z1) + fx * (at(x1 + y0 + z1) - at(x0 + y0 + z1));
    const Float4 c11 = at(x0 + y1 + z1) + fx * (at(x1 + y1 + z1) - at(x0 + y1 + z1));
    const Float4 c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
    return c0 + fz * (c1 - c0);
  }

  // Voxels are stored in bricks of kBrick^3, x fastest within a brick and
  // bricks x fastest: a ray's samples and its neighbours' read the same few
  // kilobytes in any direction, where rows of a linear layout lie hundreds of
  // kilobytes apart along z. Voxel (i, j, k) is at byte offset_x[i] +
  // offset_y[j] + offset_z[k], each offset a brick's start plus the place
  // within it (in bytes: no scaling per corner).
  static constexpr int kBrick = 4;
  static constexpr std::size_t kBytesPerVoxel = sizeof(Float4);

  // What the shading volume of a grid of `size` takes, bricks' padding
  // included, for the memory check before anything is allocated. In floating
  // point: the sides come from file headers and may be absurd.
  static double bytes_for(const GridSize& size) {
    double voxels = 1;
    for (int a = 0; a < 3; ++a) voxels *= std::ceil(static_cast<double>(size[a]) / kBrick) * kBrick;
    return voxels * static_cast<double>(kBytesPerVoxel);
  }

 private:
  std::vector<Float4, HugePageAllocator<Float4>> data_;  // huge pages: see huge_page_allocator.h
  std::vector<std::ptrdiff_t> offset_x_, offset_y_, offset_z_;
  std::array<int, 3> last_cell_{};
};

}  // namespace deflect
