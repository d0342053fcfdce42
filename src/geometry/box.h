#pragma once
#include "geometry/shape.h"

namespace deflect {

// Axis-aligned box. The corners may be given in any order.
class Box final : public Shape {
 public:
  Box(const Vec3& min, const Vec3& max);

  std::optional<double> intersect(const Ray& ray, Interval range) const override;
  Vec3 normal(const Vec3& p) const override;
  bool inside(const Vec3& p) const override;
  Bounds bounds() const override;
  double signed_distance(const Vec3& p) const override;

 private:
  Vec3 lo_, hi_;
};

}  // namespace deflect
