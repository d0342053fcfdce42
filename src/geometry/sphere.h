#pragma once
#include "geometry/shape.h"

namespace deflect {

class Sphere final : public Shape {
 public:
  Sphere(const Vec3& center, double radius);

  std::optional<double> intersect(const Ray& ray, Interval range) const override;
  Vec3 normal(const Vec3& p) const override;
  bool inside(const Vec3& p) const override;
  Bounds bounds() const override;
  double signed_distance(const Vec3& p) const override;

  const Vec3& center() const { return center_; }
  double radius() const { return radius_; }

 private:
  Vec3 center_;
  double radius_;
};

}  // namespace deflect
