#pragma once
#include "geometry/shape.h"

namespace deflect {

// Infinite plane through `point`; `normal` (normalised here) points outside, so
// the half-space behind it counts as inside for CSG.
class Plane final : public Shape {
 public:
  Plane(const Vec3& point, const Vec3& normal);

  std::optional<double> intersect(const Ray& ray, Interval range) const override;
  Vec3 normal(const Vec3& p) const override;
  bool inside(const Vec3& p) const override;
  Bounds bounds() const override;
  double signed_distance(const Vec3& p) const override;

 private:
  Vec3 point_, normal_;
};

}  // namespace deflect
