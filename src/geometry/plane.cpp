#include "geometry/plane.h"

namespace deflect {

Plane::Plane(const Vec3& point, const Vec3& normal) : point_(point), normal_(normalize(normal)) {}

std::optional<double> Plane::intersect(const Ray& ray, Interval range) const {
  const double denom = dot(normal_, ray.direction);
  if (denom == 0.0) return std::nullopt;  // parallel: no single hit, even when in the plane
  const double t = dot(normal_, point_ - ray.origin) / denom;
  if (range.contains(t)) return t;
  return std::nullopt;
}

Vec3 Plane::normal(const Vec3&) const { return normal_; }

bool Plane::inside(const Vec3& p) const { return signed_distance(p) < 0.0; }

Bounds Plane::bounds() const { return Bounds::infinite(); }

double Plane::signed_distance(const Vec3& p) const { return dot(normal_, p - point_); }

}  // namespace deflect
