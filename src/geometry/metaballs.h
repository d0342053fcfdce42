#pragma once
#include <vector>

#include "geometry/sdf_shape.h"

namespace deflect {

// Smooth union of balls: the sphere distances folded with the polynomial smooth
// minimum of width `smoothness` (k = 0 is the hard union). The fold stays
// 1-Lipschitz, so sphere tracing it is safe.
class Metaballs final : public SdfShape {
 public:
  struct Ball {
    Vec3 center;
    double radius = 1.0;
  };

  Metaballs(std::vector<Ball> balls, double smoothness);

  double distance(const Vec3& p) const override;
  Vec3 gradient(const Vec3& p) const override;
  Bounds bounds() const override;

  const std::vector<Ball>& balls() const { return balls_; }
  double smoothness() const { return k_; }

 private:
  // Distance and its gradient in one pass; the gradient is the blend weights
  // applied to the ball gradients.
  double evaluate(const Vec3& p, Vec3* grad) const;

  std::vector<Ball> balls_;
  double k_;
};

}  // namespace deflect
