#pragma once
#include <algorithm>
#include <limits>

#include "core/interval.h"
#include "core/ray.h"

namespace deflect {

// Axis-aligned box; the default is empty, `infinite()` covers all of space.
struct Bounds {
  Vec3 lo = splat<3>(std::numeric_limits<double>::infinity());
  Vec3 hi = splat<3>(-std::numeric_limits<double>::infinity());

  static Bounds infinite() {
    const double inf = std::numeric_limits<double>::infinity();
    return {splat<3>(-inf), splat<3>(inf)};
  }
  bool is_empty() const { return lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2]; }
  void extend(const Vec3& p) {
    lo = min(lo, p);
    hi = max(hi, p);
  }
  void extend(const Bounds& b) {
    lo = min(lo, b.lo);
    hi = max(hi, b.hi);
  }
  // Slab test: the part of `range` where the ray is inside the box (may be empty).
  Interval clip(const Ray& ray, Interval range) const {
    for (int i = 0; i < 3; ++i) {
      const double inv = 1.0 / ray.direction[i];
      double a = (lo[i] - ray.origin[i]) * inv, b = (hi[i] - ray.origin[i]) * inv;
      if (a > b) std::swap(a, b);
      if (a == a) range.lo = std::max(range.lo, a);  // NaN: ray lies in the slab plane
      if (b == b) range.hi = std::min(range.hi, b);
    }
    return range;
  }
};

}  // namespace deflect
