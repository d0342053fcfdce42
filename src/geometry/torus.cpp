#include "geometry/torus.h"

#include <algorithm>
#include <cmath>

#include "geometry/polynomial.h"

namespace deflect {

Torus::Torus(const Vec3& center, const Vec3& axis, double major_radius, double minor_radius)
    : center_(center), axis_(normalize(axis)), major_(std::abs(major_radius)), minor_(std::abs(minor_radius)) {}

std::optional<double> Torus::intersect(const Ray& ray, Interval range) const {
  // Restrict to the bounding sphere and restart the ray at the first point of the
  // restricted range: the quartic's coefficients then stay of order R^4 instead
  // of |origin|^4, which keeps distant rays from losing all their digits.
  const double rb = major_ + minor_;
  const Vec3 oc = ray.origin - center_;
  const double b = dot(oc, ray.direction);
  const double disc = rb * rb - length_squared(oc - ray.direction * b);
  if (disc < 0.0) return std::nullopt;
  const double h = std::sqrt(disc);
  const double t_lo = std::max(range.lo, -b - h), t_hi = std::min(range.hi, -b + h);
  if (!(t_lo <= t_hi)) return std::nullopt;

  const Vec3 o = oc + ray.direction * t_lo;
  const Vec3& d = ray.direction;
  // (|x|^2 + R^2 - r^2)^2 = 4 R^2 |x_across|^2 with x = o + s d and |d| = 1.
  const double oa = dot(o, axis_), da = dot(d, axis_);
  const double m = dot(o, d);
  const double k = length_squared(o) + major_ * major_ - minor_ * minor_;
  const double a2 = 1.0 - da * da, a1 = m - oa * da, a0 = length_squared(o) - oa * oa;
  const double r4 = 4.0 * major_ * major_;
  Polynomial p;
  p.degree = 4;
  p.c = {k * k - r4 * a0, 4.0 * m * k - 2.0 * r4 * a1, 4.0 * m * m + 2.0 * k - r4 * a2, 4.0 * m, 1.0};
  const Roots roots = roots_in(p, 0.0, t_hi - t_lo);
  if (roots.count == 0) return std::nullopt;
  return std::min(t_lo + roots.t[0], t_hi);  // rounding must not push it out of range
}

Vec3 Torus::normal(const Vec3& p) const {
  const Vec3 rel = p - center_;
  const Vec3 across = rel - axis_ * dot(rel, axis_);
  const double l = length(across);
  if (l == 0.0) return normalize(rel);  // on the axis: not on the surface anyway
  return normalize(rel - across * (major_ / l));  // away from the nearest point of the core circle
}

bool Torus::inside(const Vec3& p) const { return signed_distance(p) < 0.0; }

Bounds Torus::bounds() const {
  // The core circle reaches R * sqrt(1 - axis_i^2) along world axis i; the tube adds r.
  Vec3 ext;
  for (int i = 0; i < 3; ++i) {
    ext[i] = major_ * std::sqrt(std::max(0.0, 1.0 - axis_[i] * axis_[i])) + minor_;
  }
  return {center_ - ext, center_ + ext};
}

double Torus::signed_distance(const Vec3& p) const {
  const Vec3 rel = p - center_;
  const double along = dot(rel, axis_);
  const double radial = length(rel - axis_ * along);
  return std::hypot(radial - major_, along) - minor_;
}

}  // namespace deflect
