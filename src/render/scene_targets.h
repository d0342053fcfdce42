#pragma once
// The hit targets of a deflected scene (core/hit_targets.h): every object's box,
// and an occupancy grid of the objects' part boxes (a mesh's triangles) over the
// region the curved parts of rays can reach.
#include "core/hit_targets.h"
#include "render/scene.h"

namespace deflect {

// About this many cells in the grid; the region is cut into cubes.
inline constexpr double kTargetGridCells = 1 << 18;
inline constexpr int kTargetGridMaxCellsPerAxis = 256;

HitTargets scene_hit_targets(const Scene& scene, double grid_cells = kTargetGridCells);

}  // namespace deflect
