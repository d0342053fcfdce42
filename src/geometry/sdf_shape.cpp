#include "geometry/sdf_shape.h"

#include <algorithm>
#include <cmath>

namespace deflect {

Vec3 SdfShape::gradient(const Vec3& p) const {
  // Step ~ cbrt(eps) relative to the coordinates balances truncation and rounding.
  const double scale = 1.0 + std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
  const double h = 6e-6 * scale;
  Vec3 g;
  for (std::size_t i = 0; i < 3; ++i) {
    Vec3 e;
    e[i] = h;
    g[i] = (distance(p + e) - distance(p - e)) / (2.0 * h);
  }
  return g;
}

std::optional<double> SdfShape::intersect(const Ray& ray, Interval range) const {
  // Start at the bounding box: outside it the distance is positive by contract,
  // and the trace needs a finite range.
  const Bounds box = bounds();
  if (box.is_empty()) return std::nullopt;  // Bounds::clip does not reject empty boxes
  range = box.clip(ray, range);
  if (range.empty()) return std::nullopt;
  return sphere_trace([this](const Vec3& p) { return distance(p); }, ray, range, options_);
}

}  // namespace deflect
