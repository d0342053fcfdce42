#include "volume/shading_volume.h"

#include <tbb/parallel_for.h>

#include <cmath>

namespace deflect {

ShadingVolume::ShadingVolume(const VolumeGrid& grid) {
  const GridSize& n = grid.size();
  for (int a = 0; a < 3; ++a) last_cell_[a] = static_cast<int>(n[a] - 2);
  // Whole bricks per axis; the few voxels past the grid's end are never read.
  std::ptrdiff_t bricks[3];
  for (int a = 0; a < 3; ++a) bricks[a] = static_cast<std::ptrdiff_t>((n[a] + kBrick - 1) / kBrick);
  constexpr std::ptrdiff_t kVoxels = kBrick * kBrick * kBrick;
  const std::ptrdiff_t brick_stride[3] = {kVoxels, kVoxels * bricks[0], kVoxels * bricks[0] * bricks[1]};
  const std::ptrdiff_t inner_stride[3] = {1, kBrick, kBrick * kBrick};
  std::vector<std::ptrdiff_t>* offsets[3] = {&offset_x_, &offset_y_, &offset_z_};
  for (int a = 0; a < 3; ++a) {
    offsets[a]->resize(static_cast<std::size_t>(n[a]));
    for (std::int64_t i = 0; i < n[a]; ++i)
      (*offsets[a])[static_cast<std::size_t>(i)] =
          static_cast<std::ptrdiff_t>(sizeof(Float4)) * ((i / kBrick) * brick_stride[a] + (i % kBrick) * inner_stride[a]);
  }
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
  data_.resize(static_cast<std::size_t>(brick_stride[2] * bricks[2]));
  tbb::parallel_for(std::int64_t{0}, n[2], [&](std::int64_t k) {
    for (std::int64_t j = 0; j < n[1]; ++j)
      for (std::int64_t i = 0; i < n[0]; ++i) {
        const Vec3 g = gradient(i, j, k);
        data_[static_cast<std::size_t>(offset_x_[i] + offset_y_[j] + offset_z_[k]) / sizeof(Float4)] =
            Float4{grid.at(i, j, k), static_cast<float>(g[0]), static_cast<float>(g[1]), static_cast<float>(g[2])};
      }
  });
}

}  // namespace deflect
