#pragma once
#include "geometry/shape.h"

namespace deflect {

enum class CsgOp { Union, Intersection, Difference };

// Boolean combination of two solids; Difference is a minus b. Owns its children,
// which may themselves be Csg nodes. Stateless after construction, so it is safe
// to trace from many threads.
class Csg final : public Shape {
 public:
  using Op = CsgOp;

  Csg(CsgOp op, ShapePtr a, ShapePtr b);

  std::optional<double> intersect(const Ray& ray, Interval range) const override;
  Vec3 normal(const Vec3& p) const override;
  bool inside(const Vec3& p) const override;
  Bounds bounds() const override;
  double signed_distance(const Vec3& p) const override;

  CsgOp op() const { return op_; }
  const Shape& a() const { return *a_; }
  const Shape& b() const { return *b_; }

 private:
  // Whether a hit on child `from_a ? a : b` at p lies on the combined surface.
  bool accepts(bool from_a, const Vec3& p) const;
  Bounds combined_bounds() const;

  CsgOp op_;
  ShapePtr a_, b_;
  Bounds bounds_;  // cached: deep trees would otherwise recompute it per ray
};

}  // namespace deflect
