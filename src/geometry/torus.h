#pragma once
#include "geometry/shape.h"

namespace deflect {

// Ring torus around `axis` (normalised here) through `center`: the tube of radius
// minor_radius around the circle of radius major_radius in the plane normal to axis.
class Torus final : public Shape {
 public:
  Torus(const Vec3& center, const Vec3& axis, double major_radius, double minor_radius);

  std::optional<double> intersect(const Ray& ray, Interval range) const override;
  Vec3 normal(const Vec3& p) const override;
  bool inside(const Vec3& p) const override;
  Bounds bounds() const override;
  double signed_distance(const Vec3& p) const override;

 private:
  Vec3 center_, axis_;
  double major_, minor_;
};

}  // namespace deflect
