#include "core/hit_targets.h"

#include <algorithm>

namespace deflect {

bool ball_meets_box(const Vec3& center, double radius, const TargetBox& box) {
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double below = box.lo[i] - center[i], above = center[i] - box.hi[i];
    const double gap = std::max({below, above, 0.0});  // NaN for a NaN centre: kept, see below
    d2 += gap * gap;
  }
  return !(d2 > radius * radius);  // a NaN ball may be anywhere
}

namespace {

bool boxes_overlap(const Vec3& lo, const Vec3& hi, const TargetBox& b) {
  return !(lo[0] > b.hi[0] || lo[1] > b.hi[1] || lo[2] > b.hi[2] || hi[0] < b.lo[0] || hi[1] < b.lo[1] ||
           hi[2] < b.lo[2]);
}

}  // namespace

bool HitTargets::may_touch_box_in_full(const Vec3& lo, const Vec3& hi) const {
  if (grid.contains(lo, hi)) {
    if (grid.any_marked(lo, hi)) return true;
    return std::any_of(ungridded.begin(), ungridded.end(), [&](const TargetBox& b) { return boxes_overlap(lo, hi, b); });
  }
  // Outside the grid's region (or NaN): the objects' boxes decide, as they would without a grid.
  // A NaN side compares false, so such a box overlaps every box.
  return std::any_of(boxes.begin(), boxes.end(), [&](const TargetBox& b) { return boxes_overlap(lo, hi, b); });
}

bool HitTargets::may_touch_ball_in_full(const Vec3& center, double radius) const {
  const Vec3 r = splat<3>(radius);
  const Vec3 lo = center - r, hi = center + r;
  if (grid.contains(lo, hi)) {
    if (grid.any_marked(lo, hi)) return true;
    return std::any_of(ungridded.begin(), ungridded.end(),
                       [&](const TargetBox& b) { return ball_meets_box(center, radius, b); });
  }
  return std::any_of(boxes.begin(), boxes.end(), [&](const TargetBox& b) { return ball_meets_box(center, radius, b); });
}

}  // namespace deflect
