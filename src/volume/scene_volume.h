#pragma once
// A volume ready to render: the grid (shared, since scenes are copied and one
// file may back several volumes), its brick ranges, and the settings the
// scene gave, with everything derived from them baked once at load time.
#include <memory>
#include <string>
#include <vector>

#include "geometry/bounds.h"
#include "volume/brick_map.h"
#include "volume/cell_mask.h"
#include "volume/shading_volume.h"
#include "volume/transfer_function.h"
#include "volume/transfer_table.h"
#include "volume/value_change_bound.h"
#include "volume/volume_grid.h"
#include "volume/specular_table.h"

namespace deflect {

enum class VolumeMode {
  Dvr,  // emission-absorption, front to back
  Mip,  // maximum intensity along the ray
  Iso,  // the first crossing of iso_value, shaded as a surface
};

// Blinn-Phong terms for gradient shading (dvr: optional; iso: always).
struct VolumeShading {
  bool enabled = true;
  double ambient = 0.25;
  double diffuse = 0.75;
  double specular = 0.2;
  double shininess = 24.0;
};

struct VolumeSettings {
  VolumeMode mode = VolumeMode::Dvr;
  TransferFunction transfer;
  double step = 0.5;        // sample spacing in voxel lengths
  double iso_value = 0.5;   // iso mode
  VolumeShading shading;
  std::string name;
  // Skip empty space (bricks, cells, the ray's clip to the visible region).
  // Off only in tests, to show that skipping changes no pixel.
  bool skip_empty = true;
};

class SceneVolume {
 public:
  SceneVolume(std::shared_ptr<const VolumeGrid> grid, VolumeSettings settings);

  const VolumeGrid& grid() const { return *grid_; }
  const std::shared_ptr<const VolumeGrid>& grid_ptr() const { return grid_; }
  const BrickMap& bricks() const { return *bricks_; }
  const VolumeSettings& settings() const { return settings_; }
  const TransferTable& table() const { return table_; }
  // Index space the rays must visit: for dvr the bricks of non-zero opacity
  // (rays that miss them do no work at all), else the whole extent.
  const Bounds& region() const { return region_; }
  // dvr: whether brick b holds any cell of non-zero opacity.
  bool brick_visible(std::size_t b) const { return visible_[b] != 0; }
  // dvr: which cells hold a value of non-zero opacity.
  const CellMask& cell_mask() const { return cell_mask_; }
  // Shaded dvr: values and gradients packed for shading (null otherwise).
  const ShadingVolume* shading_volume() const { return shading_volume_.get(); }
  const SpecularTable& specular() const { return specular_; }
  // The sample spacing in world units.
  double world_step() const { return settings_.step * grid_->voxel_length(); }
  // Iso: how much the trilinear value can change per world unit, brick by
  // brick (empty for other modes).
  const ValueChangeBound& value_change() const { return value_change_; }

 private:
  std::shared_ptr<const VolumeGrid> grid_;
  std::shared_ptr<const BrickMap> bricks_;
  VolumeSettings settings_;
  TransferTable table_;
  std::vector<std::uint8_t> visible_;
  CellMask cell_mask_;
  Bounds region_;
  std::shared_ptr<const ShadingVolume> shading_volume_;
  SpecularTable specular_;
  ValueChangeBound value_change_;
};

}  // namespace deflect
