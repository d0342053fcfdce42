#pragma once
#include <array>
#include <optional>

#include "geometry/shape.h"

namespace deflect {

// General quadric a x^2 + b y^2 + c z^2 + d xy + e xz + f yz + g x + h y + i z + j = 0,
// coefficients in that order. Inside is where the polynomial is negative. With a
// clip box, only the part of the surface in the box exists and inside() also
// requires being in the box (the box faces are not surfaces: the solid is open there).
class Quadric final : public Shape {
 public:
  explicit Quadric(const std::array<double, 10>& coefficients, std::optional<Bounds> clip = std::nullopt);

  std::optional<double> intersect(const Ray& ray, Interval range) const override;
  Vec3 normal(const Vec3& p) const override;
  bool inside(const Vec3& p) const override;
  Bounds bounds() const override;
  double signed_distance(const Vec3& p) const override;

  // The polynomial's value and gradient at p.
  double value(const Vec3& p) const;
  Vec3 gradient(const Vec3& p) const;

 private:
  bool in_clip(const Vec3& p) const;

  Mat3 a_;   // symmetric: x^T A x is the quadratic part
  Vec3 b_;   // half the linear coefficients, so the linear part is 2 b.x
  double c_;
  std::optional<Bounds> clip_;
};

}  // namespace deflect
