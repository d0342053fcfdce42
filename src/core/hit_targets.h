#pragma once
// Where something can be hit, for a flattener that feeds ray queries: a chord
// whose curve provably stays clear of every target need not meet the tolerance
// (nothing along it can be hit), and a chord clear of them need not be queried.
// Two levels: each object's box, and inside the grid's region an occupancy grid
// of the finer boxes the objects give (a mesh's triangles), which sees the air
// inside a box that the mesh fills only in part.
#include <vector>

#include "core/occupancy_grid.h"
#include "core/vec.h"

namespace deflect {

struct TargetBox {
  Vec3 lo, hi;
};

struct HitTargets {
  std::vector<TargetBox> boxes;       // every object's box
  OccupancyGrid grid;                 // inside its region: the cells the gridded objects touch
  std::vector<TargetBox> ungridded;   // the boxes of objects the grid does not hold

  // Whether the box [lo, hi] may touch something that can be hit (false only if provably not).
  bool may_touch_box(const Vec3& lo, const Vec3& hi) const;
  // Whether the ball may touch something that can be hit (false only if provably not).
  bool may_touch_ball(const Vec3& center, double radius) const;
};

// The distance test of a ball against one box.
bool ball_meets_box(const Vec3& center, double radius, const TargetBox& box);

}  // namespace deflect
