#include "volume/scene_volume.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace deflect {

namespace {

// Within a cell, the trilinear dV/di is a blend of the cell's four i-edge
// differences, so |dV/di| <= m_i, the largest difference between neighbours
// along i anywhere in the grid. The world gradient is A^T grad V (A: world to
// index), and over the box |dV/di| <= m_i its length peaks at a corner: the
// bound is the longest of A^T (+-m_x, +-m_y, +-m_z).
double steepest_value_change(const VolumeGrid& grid) {
  const GridSize n = grid.size();
  const float* v = grid.values().data();
  const std::size_t nx = static_cast<std::size_t>(n[0]), row_step = nx, slice_step = nx * static_cast<std::size_t>(n[1]);
  // Along one row, against the next one in y and in z. (GCC keeps these
  // scalar: a float max reduction is not vectorised without fast-math. It
  // runs once, at load, for iso volumes only.)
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
  // Float differences of floats: exact to half an ulp, which the caller's
  // margin covers.
  const Mat3 at = grid.world_to_index().linear.transposed();
  double longest = 0;
  for (int corner = 0; corner < 4; ++corner) {  // the other four are these negated
    const Vec3 m{{steepest[0], corner & 1 ? -steepest[1] : steepest[1], corner & 2 ? -steepest[2] : steepest[2]}};
    longest = std::max(longest, length(at * m));
  }
  return longest;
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
