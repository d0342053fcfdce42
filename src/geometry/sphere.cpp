#include "geometry/sphere.h"

#include <cmath>

namespace deflect {

Sphere::Sphere(const Vec3& center, double radius) : center_(center), radius_(std::abs(radius)) {}

std::optional<double> Sphere::intersect(const Ray& ray, Interval range) const {
  const Vec3 oc = ray.origin - center_;
  const double b = dot(oc, ray.direction);
  const double c = length_squared(oc) - radius_ * radius_;
  // r^2 - |oc - b d|^2 (squared distance from the centre to the line) instead of
  // b^2 - c: the latter cancels catastrophically for distant origins.
  const double disc = radius_ * radius_ - length_squared(oc - ray.direction * b);
  if (disc < 0.0) return std::nullopt;
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  double t0 = q, t1 = q != 0.0 ? c / q : 0.0;
  if (t0 > t1) std::swap(t0, t1);
  if (range.contains(t0)) return t0;
  if (range.contains(t1)) return t1;
  return std::nullopt;
}

Vec3 Sphere::normal(const Vec3& p) const { return normalize(p - center_); }

bool Sphere::inside(const Vec3& p) const {
  return length_squared(p - center_) < radius_ * radius_;
}

Bounds Sphere::bounds() const {
  return {center_ - splat<3>(radius_), center_ + splat<3>(radius_)};
}

double Sphere::signed_distance(const Vec3& p) const { return length(p - center_) - radius_; }

}  // namespace deflect
