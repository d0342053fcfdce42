#include "volume/scene_volume.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace deflect {

namespace {

// Within a cell, the trilinear dV/di is a blend of the cell's four i-edge
// differences, so |dV/di| <= the largest difference between neighbours along
// i anywhere in the grid, and |grad V| <= the length of those three maxima
// (per index unit). A world distance d is at most |world_to_index| d index
// units (the Frobenius norm bounds the operator norm).
double steepest_value_change(const VolumeGrid& grid) {
  const GridSize n = grid.size();
  const std::vector<float>& v = grid.values();
  const std::ptrdiff_t stride[3] = {1, static_cast<std::ptrdiff_t>(n[0]), static_cast<std::ptrdiff_t>(n[0] * n[1])};
  double steepest[3] = {0, 0, 0};
  for (std::int64_t k = 0; k < n[2]; ++k)
    for (std::int64_t j = 0; j < n[1]; ++j) {
      const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(n[0] * (j + n[1] * k));
      for (std::int64_t i = 0; i < n[0]; ++i) {
        const std::ptrdiff_t at = row + static_cast<std::ptrdiff_t>(i);
        const std::int64_t index[3] = {i, j, k};
        for (int a = 0; a < 3; ++a)
          if (index[a] + 1 < n[a])
            steepest[a] = std::max(steepest[a], std::abs(static_cast<double>(v[static_cast<std::size_t>(at + stride[a])]) -
                                                         static_cast<double>(v[static_cast<std::size_t>(at)])));
      }
    }
  double frobenius = 0;
  const Mat3& m = grid.world_to_index().linear;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) frobenius += m(r, c) * m(r, c);
  return std::sqrt(steepest[0] * steepest[0] + steepest[1] * steepest[1] + steepest[2] * steepest[2]) *
         std::sqrt(frobenius);
}

}  // namespace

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
  if (settings_.mode == VolumeMode::Iso) value_per_world_ = steepest_value_change(*grid_);
}

}  // namespace deflect
