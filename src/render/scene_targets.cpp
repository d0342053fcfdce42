#include "render/scene_targets.h"

#include <algorithm>
#include <cmath>

namespace deflect {
namespace {

bool finite(const Bounds& b) {
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(b.lo[a]) || !std::isfinite(b.hi[a])) return false;
  return !b.is_empty();
}

Bounds overlap(const Bounds& a, const Bounds& b) { return {max(a.lo, b.lo), min(a.hi, b.hi)}; }

// Where the curved parts of rays go: the deflectors' balls, grown by the
// farthest one deflector moves a point. Not a bound the answers rely on (a
// query outside the grid's region falls back to the objects' boxes), only
// where a grid pays.
Bounds field_reach(const DeflectorField& field) {
  Bounds reach;
  double push = 0;
  for (const Deflector& d : field.deflectors()) push = std::max(push, length(d.gravity));
  for (const Deflector& d : field.deflectors()) {
    const Vec3 r = splat<3>(d.radius + push);
    reach.extend(Bounds{d.center - r, d.center + r});
  }
  return reach;
}

}  // namespace

HitTargets scene_hit_targets(const Scene& scene, double grid_cells) {
  HitTargets targets;
  Bounds objects;
  for (const SceneObject& o : scene.objects) {
    targets.boxes.push_back({o.bounds.lo, o.bounds.hi});
    if (finite(o.bounds)) objects.extend(o.bounds);
  }
  const Bounds region = overlap(field_reach(scene.field), objects);
  if (scene.field.empty() || !finite(region)) return targets;

  const Vec3 extent = region.hi - region.lo;
  const double volume = std::max(extent[0], 1e-12) * std::max(extent[1], 1e-12) * std::max(extent[2], 1e-12);
  const double cell = std::cbrt(volume / grid_cells);
  targets.grid = OccupancyGrid(region.lo, region.hi, cell, kTargetGridMaxCellsPerAxis);
  for (const SceneObject& o : scene.objects) {
    if (!finite(o.bounds)) {
      targets.ungridded.push_back({o.bounds.lo, o.bounds.hi});
      continue;
    }
    o.shape->for_each_part_box(region, [&](const Bounds& b) { targets.grid.mark(b.lo, b.hi); });
  }
  targets.grid.seal();
  return targets;
}

}  // namespace deflect
