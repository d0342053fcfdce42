#include "volume/scene_volume.h"

#include <stdexcept>

namespace deflect {

SceneVolume::SceneVolume(std::shared_ptr<const VolumeGrid> grid, VolumeSettings settings)
    : grid_(std::move(grid)), settings_(std::move(settings)) {
  if (!grid_) throw std::invalid_argument("SceneVolume needs a grid");
  if (!(settings_.step > 0)) throw std::invalid_argument("the step must be positive");
  bricks_ = std::make_shared<const BrickMap>(*grid_);
  table_ = TransferTable(settings_.transfer, settings_.step);
  visible_.resize(bricks_->count());
  if (settings_.mode == VolumeMode::Dvr) {
    cell_mask_ = CellMask(*grid_, *bricks_, table_);
    // A brick is visible when any of its cells is: finer than the brick's own
    // value range, which may straddle an opacity peak no cell reaches.
    for (std::size_t b = 0; b < visible_.size(); ++b) visible_[b] = cell_mask_.brick_any(b) ? 1 : 0;
  }
  const Vec3 extent = grid_->index_extent();
  if (settings_.mode != VolumeMode::Dvr || !settings_.skip_empty) {
    region_ = {{}, extent};
  } else {
    for (std::size_t b = 0; b < visible_.size(); ++b) {
      if (!visible_[b]) continue;
      const auto o = bricks_->brick_origin(b);
      const Vec3 lo{{static_cast<double>(o[0]), static_cast<double>(o[1]), static_cast<double>(o[2])}};
      region_.extend(lo);
      region_.extend(min(lo + splat<3>(BrickMap::kBrick), extent));
    }
  }
  // Iso-surfaces shade one point per ray: finite differences suffice there.
  if (settings_.mode == VolumeMode::Dvr && settings_.shading.enabled)
    shading_volume_ = std::make_shared<const ShadingVolume>(*grid_);
  specular_ = SpecularTable(settings_.shading.shininess);
  if (settings_.mode == VolumeMode::Iso) value_change_ = ValueChangeBound(*grid_, *bricks_);
}

}  // namespace deflect
