#include "volume/pull_back.h"

#include <tbb/parallel_for.h>

namespace deflect {

VolumeGrid pull_back(const VolumeGrid& volume, const DeflectorField& field) {
  const GridSize& n = volume.size();
  const Vec3 extent = volume.index_extent();
  const Affine3& to_world = volume.index_to_world();
  const Affine3& to_index = volume.world_to_index();
  std::vector<float> values(volume.voxel_count());
  tbb::parallel_for(std::int64_t{0}, n[2], [&](std::int64_t k) {
    for (std::int64_t j = 0; j < n[1]; ++j)
      for (std::int64_t i = 0; i < n[0]; ++i) {
        const Vec3 x = to_world.apply({{static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)}});
        const Vec3 p = to_index.apply(field.transform(x));
        const bool inside = p[0] >= 0 && p[1] >= 0 && p[2] >= 0 && p[0] <= extent[0] && p[1] <= extent[1] &&
                            p[2] <= extent[2];
        values[static_cast<std::size_t>(i + n[0] * (j + n[1] * k))] = inside ? volume.sample(p) : 0.0f;
      }
  });
  return VolumeGrid(n, std::move(values), to_world);
}

}  // namespace deflect
