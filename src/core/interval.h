#pragma once
// A closed parameter range [lo, hi] along a ray. Curved rays are lists of these.
#include <algorithm>
#include <limits>

namespace deflect {

struct Interval {
  double lo = 0.0;
  double hi = std::numeric_limits<double>::infinity();

  constexpr bool empty() const { return !(lo <= hi); }
  constexpr bool contains(double t) const { return lo <= t && t <= hi; }
  constexpr double length() const { return hi - lo; }
  constexpr Interval intersect(const Interval& o) const {
    return {std::max(lo, o.lo), std::min(hi, o.hi)};
  }
};

}  // namespace deflect
