#include "volume/shading_volume.h"

#include <tbb/parallel_for.h>

#include <cmath>

namespace deflect {

ShadingVolume::ShadingVolume(const VolumeGrid& grid) {
  const GridSize& n = grid.size();
  stride_y_ = static_cast<std::ptrdiff_t>(n[0]);
  stride_z_ = static_cast<std::ptrdiff_t>(n[0] * n[1]);
  for (int a = 0; a < 3; ++a) last_cell_[a] = static_cast<int>(n[a] - 2);
  // grad_world = A^-T grad_index for x = A i + o.
  const Mat3 to_world = grid.world_to_index().linear.transposed();
  const auto gradient = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    const std::int64_t at[3] = {i, j, k};
    Vec3 gi;
    for (int a = 0; a < 3; ++a) {
      std::int64_t lo[3] = {i, j, k}, hi[3] = {i, j, k};
      lo[a] = std::max<std::int64_t>(0, at[a] - 1);
      hi[a] = std::min<std::int64_t>(n[a] - 1, at[a] + 1);
      gi[a] = (grid.at(hi[0], hi[1], hi[2]) - grid.at(lo[0], lo[1], lo[2])) / static_cast<double>(hi[a] - lo[a]);
    }
    return to_world * gi;
  };
  data_.resize(grid.voxel_count());
  tbb::parallel_for(std::int64_t{0}, n[2], [&](std::int64_t k) {
    for (std::int64_t j = 0; j < n[1]; ++j)
      for (std::int64_t i = 0; i < n[0]; ++i) {
        const Vec3 g = gradient(i, j, k);
        data_[static_cast<std::size_t>(i + n[0] * (j + n[1] * k))] =
            Float4{grid.at(i, j, k), static_cast<float>(g[0]), static_cast<float>(g[1]), static_cast<float>(g[2])};
      }
  });
}

}  // namespace deflect
