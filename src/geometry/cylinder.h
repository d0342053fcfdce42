#pragma once
#include "geometry/shape.h"

namespace deflect {

// Finite, capped circular cylinder: centred at `center`, reaching height/2 along
// both +axis and -axis. `axis` is normalised here.
class Cylinder final : public Shape {
 public:
  Cylinder(const Vec3& center, const Vec3& axis, double radius, double height);

  std::optional<double> intersect(const Ray& ray, Interval range) const override;
  Vec3 normal(const Vec3& p) const override;
  bool inside(const Vec3& p) const override;
  Bounds bounds() const override;
  double signed_distance(const Vec3& p) const override;

 private:
  Vec3 center_, axis_;
  double radius_, half_height_;
};

}  // namespace deflect
