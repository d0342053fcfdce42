#include "volume/voxelizer.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace deflect {

namespace {

double voxel_size(const VoxelizeSpec& spec) {
  if (spec.resolution < 2) throw std::invalid_argument("the resolution must be at least 2 voxels");
  if (spec.region.is_empty()) throw std::invalid_argument("the region is empty");
  const Vec3 extent = spec.region.hi - spec.region.lo;
  const double longest = std::max({extent[0], extent[1], extent[2]});
  if (!(longest > 0) || !std::isfinite(longest)) throw std::invalid_argument("the region must have a finite size");
  return longest / (spec.resolution - 1);
}

}  // namespace

GridSize voxelize_size(const VoxelizeSpec& spec) {
  const double voxel = voxel_size(spec);
  const Vec3 extent = spec.region.hi - spec.region.lo;
  GridSize size;
  for (int a = 0; a < 3; ++a)
    size[a] = std::max<std::int64_t>(2, static_cast<std::int64_t>(std::ceil(extent[a] / voxel - 1e-9)) + 1);
  return size;
}

VolumeGrid voxelize(const Shape& shape, const VoxelizeSpec& spec) {
  const double voxel = voxel_size(spec);
  const GridSize size = voxelize_size(spec);
  std::vector<float> values(static_cast<std::size_t>(size[0] * size[1] * size[2]));
  const double width = spec.softness * voxel;
  tbb::parallel_for(std::int64_t{0}, size[2], [&](std::int64_t k) {
    for (std::int64_t j = 0; j < size[1]; ++j)
      for (std::int64_t i = 0; i < size[0]; ++i) {
        const Vec3 p = spec.region.lo + Vec3{{static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)}} * voxel;
        const double d = shape.signed_distance(p);
        const double v = width > 0 ? std::clamp(0.5 - d / width, 0.0, 1.0) : (d <= 0 ? 1.0 : 0.0);
        values[static_cast<std::size_t>(i + size[0] * (j + size[1] * k))] = static_cast<float>(v);
      }
  });
  Affine3 affine;
  for (int a = 0; a < 3; ++a) affine.linear(a, a) = voxel;
  affine.offset = spec.region.lo;
  return VolumeGrid(size, std::move(values), affine);
}

Bounds voxelize_region(const Shape& shape, int resolution, double margin_voxels) {
  const Bounds b = shape.bounds();
  const Vec3 extent = b.hi - b.lo;
  const double longest = std::max({extent[0], extent[1], extent[2]});
  if (b.is_empty() || !std::isfinite(longest))
    throw std::invalid_argument("the shape is unbounded: give the region's \"min\" and \"max\"");
  // Grow by the margin measured in voxels of the grown region itself. A
  // coarse grid keeps at least half its voxels for the shape: the margin is at
  // most a quarter of the grid on each side (else at resolution 8 the default
  // 3.5 voxels a side left none, and the shape fell between the samples).
  const double margin = std::min(margin_voxels, (resolution - 1) / 4.0);
  const double voxel = longest / std::max(1.0, resolution - 1 - 2 * margin);
  const Vec3 pad = splat<3>(margin * voxel);
  return {b.lo - pad, b.hi + pad};
}

}  // namespace deflect
