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
  const float* v = grid.values().data();
  const std::size_t nx = static_cast<std::size_t>(n[0]), row_step = nx, slice_step = nx * static_cast<std::size_t>(n[1]);
  // Along one row, against the next one in y and in z: contiguous loops the
  // compiler vectorises (this reads every voxel once per axis, at load).
  const auto steepest_between = [nx](const float* a, const float* b, float& m) {
    for (std::size_t i = 0; i < nx; ++i) m = std::max(m, std::abs(b[i] - a[i]));
  };
  float steepest[3] = {0, 0, 0};
  for (std::int64_t k = 0; k < n[2]; ++k)
    for (std::int64_t j = 0; j < n[1]; ++j) {
      const float* row = v + static_cast<std::size_t>(k) * slice_step + static_cast<std::size_t>(j) * row_step;
      for (std::size_t i = 0; i + 1 < nx; ++i) steepest[0] = std::max(steepest[0], std::abs(row[i + 1] - row[i]));
      if (j + 1 < n[1]) steepest_between(row, row + row_step, steepest[1]);
      if (k + 1 < n[2]) steepest_between(row, row + slice_step, steepest[2]);
    }
  double frobenius = 0;
  const Mat3& m = grid.world_to_index().linear;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) frobenius += m(r, c) * m(r, c);
  // Float differences of floats: exact to half an ulp, which the caller's
  // margin covers.
  const double x = steepest[0], y = steepest[1], z = steepest[2];
  return std::sqrt(x * x + y * y + z * z) * std::sqrt(frobenius);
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
