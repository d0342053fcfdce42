#pragma once
// The world-space gradient of a volume at every voxel centre (central
// differences, one-sided at the border), for shading. Interpolating these
// trilinearly costs one fetch of 8 corners per shaded sample instead of six
// trilinear samples of the values, and gives the same smooth normals that
// precomputed-gradient ray casters (VTK's among them) shade with.
#include <vector>

#include "volume/volume_grid.h"

namespace deflect {

class GradientField {
 public:
  explicit GradientField(const VolumeGrid& grid);

  // Trilinear gradient at index-space point (x, y, z) of the grid's extent.
  Vec3 sample(float x, float y, float z) const {
    const int i = std::min(static_cast<int>(x), last_cell_[0]);
    const int j = std::min(static_cast<int>(y), last_cell_[1]);
    const int k = std::min(static_cast<int>(z), last_cell_[2]);
    const float fx = x - static_cast<float>(i), fy = y - static_cast<float>(j), fz = z - static_cast<float>(k);
    const float* p = g_.data() + 3 * (static_cast<std::ptrdiff_t>(i) + stride_y_ * j + stride_z_ * k);
    const std::ptrdiff_t sx = 3, sy = 3 * stride_y_, sz = 3 * stride_z_;
    Vec3 out;
    for (int c = 0; c < 3; ++c) {
      const float* q = p + c;
      const float c00 = q[0] + fx * (q[sx] - q[0]);
      const float c10 = q[sy] + fx * (q[sy + sx] - q[sy]);
      const float c01 = q[sz] + fx * (q[sz + sx] - q[sz]);
      const float c11 = q[sy + sz] + fx * (q[sy + sz + sx] - q[sy + sz]);
      const float c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
      out[c] = c0 + fz * (c1 - c0);
    }
    return out;
  }

 private:
  std::vector<float> g_;  // x, y, z per voxel, i fastest
  std::ptrdiff_t stride_y_ = 0, stride_z_ = 0;
  std::array<int, 3> last_cell_{};
};

}  // namespace deflect
