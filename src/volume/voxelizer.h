#pragma once
// Turns a solid into a volume (the paper's Fig. 7 teapots start as a voxelized
// box and sphere). The value is an occupancy with a soft edge,
// clamp(1/2 - d / w, 0, 1) for signed distance d and edge width w, so the
// volume's gradient gives smooth normals and iso-value 0.5 is the surface.
#include "geometry/bounds.h"
#include "geometry/shape.h"
#include "volume/volume_grid.h"

namespace deflect {

struct VoxelizeSpec {
  Bounds region;            // world box the grid covers (voxel centres on its faces)
  int resolution = 64;      // voxels along the region's longest side
  double softness = 1.5;    // edge width w, in voxels
};

// The grid's size for spec (cubic voxels, the longest side at resolution);
// throws std::invalid_argument for an empty region or a resolution below 2.
GridSize voxelize_size(const VoxelizeSpec& spec);

// The grid over spec.region; throws as voxelize_size().
VolumeGrid voxelize(const Shape& shape, const VoxelizeSpec& spec);

// The shape's bounds grown by `margin_voxels` of a `resolution` grid, so the
// soft edge fits inside; throws std::invalid_argument for unbounded shapes.
Bounds voxelize_region(const Shape& shape, int resolution, double margin_voxels);

}  // namespace deflect
