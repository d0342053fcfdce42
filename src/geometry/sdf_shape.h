#pragma once
// Base for shapes defined by a conservative signed distance function: it supplies
// intersect (sphere tracing within bounds()), normal (gradient), inside and
// signed_distance, so a new implicit shape only writes distance() and bounds().
#include "geometry/shape.h"
#include "geometry/sphere_tracer.h"

namespace deflect {

class SdfShape : public Shape {
 public:
  // Signed distance bound: negative inside, |grad| <= trace_options().lipschitz.
  virtual double distance(const Vec3& p) const = 0;
  // Gradient of distance(); the default uses central differences.
  virtual Vec3 gradient(const Vec3& p) const;

  std::optional<double> intersect(const Ray& ray, Interval range) const override;
  Vec3 normal(const Vec3& p) const override { return normalize(gradient(p)); }
  bool inside(const Vec3& p) const override { return distance(p) < 0.0; }
  double signed_distance(const Vec3& p) const override { return distance(p); }

  const SphereTraceOptions& trace_options() const { return options_; }

 protected:
  SdfShape() = default;
  explicit SdfShape(const SphereTraceOptions& options) : options_(options) {}

 private:
  SphereTraceOptions options_;
};

}  // namespace deflect
