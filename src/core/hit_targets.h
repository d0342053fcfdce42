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

class HitTargets {
 public:
  std::vector<TargetBox> boxes;       // every object's box
  OccupancyGrid grid;                 // inside its region: the cells the gridded objects touch
  std::vector<TargetBox> ungridded;   // the boxes of objects the grid does not hold

  // Whether the box [lo, hi] may touch something that can be hit (false only if provably not).
  bool may_touch_box(const Vec3& lo, const Vec3& hi) const {
    if (ungridded.empty() && grid.contains(lo, hi)) return grid.any_marked(lo, hi);  // the common case, inline
    return may_touch_box_in_full(lo, hi);
  }
  // Whether the ball may touch something that can be hit (false only if provably not).
  // The ball's box holds the ball: a box clear of every marked cell is a clear ball.
  bool may_touch_ball(const Vec3& center, double radius) const {
    const Vec3 r = splat<3>(radius);
    if (ungridded.empty() && grid.contains(center - r, center + r)) return grid.any_marked(center - r, center + r);
    return may_touch_ball_in_full(center, radius);
  }

 private:
  bool may_touch_box_in_full(const Vec3& lo, const Vec3& hi) const;
  bool may_touch_ball_in_full(const Vec3& center, double radius) const;
};

// The distance test of a ball against one box.
bool ball_meets_box(const Vec3& center, double radius, const TargetBox& box);

}  // namespace deflect
