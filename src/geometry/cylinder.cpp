#include "geometry/cylinder.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace deflect {

Cylinder::Cylinder(const Vec3& center, const Vec3& axis, double radius, double height)
    : center_(center), axis_(normalize(axis)), radius_(std::abs(radius)), half_height_(0.5 * std::abs(height)) {}

std::optional<double> Cylinder::intersect(const Ray& ray, Interval range) const {
  const Vec3 oc = ray.origin - center_;
  const double oa = dot(oc, axis_), da = dot(ray.direction, axis_);
  const Vec3 op = oc - axis_ * oa, dp = ray.direction - axis_ * da;  // parts across the axis
  const double r2 = radius_ * radius_;

  double best = std::numeric_limits<double>::infinity();
  auto consider = [&](double t) {
    if (range.contains(t) && t < best) best = t;
  };

  // Side: |op + t dp|^2 = r^2. As for the sphere, the discriminant is taken from
  // the line's distance to the axis, |op x dp|^2 / |dp|^2, to avoid cancellation.
  const double a = length_squared(dp);
  if (a > 0.0) {
    const double b = dot(op, dp);
    const double disc = a * r2 - length_squared(cross(op, dp));
    if (disc >= 0.0) {
      const double q = -(b + std::copysign(std::sqrt(disc), b));
      const double roots[2] = {q / a, q != 0.0 ? (length_squared(op) - r2) / q : 0.0};
      for (double t : roots) {
        if (std::abs(oa + t * da) <= half_height_) consider(t);
      }
    }
  }
  // Caps: the planes at +-h/2 along the axis, within the radius.
  if (da != 0.0) {
    for (double s : {-half_height_, half_height_}) {
      const double t = (s - oa) / da;
      if (length_squared(op + dp * t) <= r2) consider(t);
    }
  }
  if (best == std::numeric_limits<double>::infinity()) return std::nullopt;
  return best;
}

Vec3 Cylinder::normal(const Vec3& p) const {
  const Vec3 rel = p - center_;
  const double along = dot(rel, axis_);
  const Vec3 across = rel - axis_ * along;
  const double radial = length(across);
  // Whichever surface piece is nearer owns p; on the rim either answer is right.
  const double to_cap = std::abs(std::abs(along) - half_height_);
  const double to_side = std::abs(radial - radius_);
  if (to_cap < to_side || radial == 0.0) return along >= 0 ? axis_ : -axis_;
  return across / radial;
}

bool Cylinder::inside(const Vec3& p) const {
  const Vec3 rel = p - center_;
  const double along = dot(rel, axis_);
  return std::abs(along) < half_height_ && length_squared(rel - axis_ * along) < radius_ * radius_;
}

Bounds Cylinder::bounds() const {
  // Each cap disc reaches r * sqrt(1 - axis_i^2) along world axis i.
  Vec3 ext;
  for (int i = 0; i < 3; ++i) {
    const double u = axis_[i];
    ext[i] = std::abs(u) * half_height_ + radius_ * std::sqrt(std::max(0.0, 1.0 - u * u));
  }
  return {center_ - ext, center_ + ext};
}

double Cylinder::signed_distance(const Vec3& p) const {
  const Vec3 rel = p - center_;
  const double along = dot(rel, axis_);
  const double dr = length(rel - axis_ * along) - radius_;
  const double dh = std::abs(along) - half_height_;
  const double out = std::hypot(std::max(dr, 0.0), std::max(dh, 0.0));
  return out > 0 ? out : std::max(dr, dh);
}

}  // namespace deflect
