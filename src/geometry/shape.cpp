#include "geometry/shape.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace deflect {

double Shape::signed_distance(const Vec3& p) const {
  // Grow a probe along the normal until one side disagrees with p's membership;
  // the probe length bounds the distance well enough to rank CSG children.
  const bool in = inside(p);
  const Vec3 n = normal(p);
  const double scale = 1.0 + std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
  for (double h = 1e-10 * scale; h < 1e6 * scale; h *= 2.0) {
    if (inside(p + n * h) != in || inside(p - n * h) != in) return in ? -h : h;
  }
  const double inf = std::numeric_limits<double>::infinity();
  return in ? -inf : inf;
}

std::optional<double> Shape::intersect_segment(const Vec3& a, const Vec3& b, Interval fraction) const {
  const UnitSegment segment = UnitSegment::of(a, b);
  if (!(segment.length > 0)) return std::nullopt;
  return segment.intersect(*this, fraction);
}

UnitSegment UnitSegment::of(const Vec3& a, const Vec3& b) {
  const Vec3 chord = b - a;
  const double len = deflect::length(chord);
  if (!(len > 0)) return {{a, {}}, 0.0};
  return {{a, chord / len}, len};
}

std::optional<double> UnitSegment::intersect(const Shape& shape, Interval fraction) const {
  const auto t = shape.intersect(ray, {fraction.lo * length, fraction.hi * length});
  if (!t) return std::nullopt;
  return *t / length;
}

}  // namespace deflect
