#pragma once
// How fast a volume's trilinear value can change along any path, per world
// unit, brick by brick. Iso mode needs it through deflectors: a sample on a
// flattening chord lies within the chord's error of the point the curve
// shows, so its value is within that error times this bound of the curve's.
// Per brick, so one sharp voxel somewhere does not make every sample of a
// smooth region near the iso-value look at the curve.
#include <cstddef>
#include <vector>

#include "volume/brick_map.h"
#include "volume/volume_grid.h"

namespace deflect {

class ValueChangeBound {
 public:
  ValueChangeBound() = default;
  ValueChangeBound(const VolumeGrid& grid, const BrickMap& bricks);

  // A bound on |V(p) - V(q)| / |p - q| (world units) for p in brick b and q
  // within `reach` world units of p (clamped into the grid's extent, as the
  // samples are).
  double per_world(std::size_t b, double reach) const { return reach <= near_reach_ ? near_[b] : global_; }

 private:
  std::vector<float> near_;  // per brick: over the cells within a brick's width of it
  double global_ = 0;        // over the whole grid
  double near_reach_ = 0;    // the world distance within which near_ holds
};

}  // namespace deflect
