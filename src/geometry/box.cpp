#include "geometry/box.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace deflect {

Box::Box(const Vec3& min_corner, const Vec3& max_corner)
    : lo_(min(min_corner, max_corner)), hi_(max(min_corner, max_corner)) {}

std::optional<double> Box::intersect(const Ray& ray, Interval range) const {
  const double inf = std::numeric_limits<double>::infinity();
  double t_near = -inf, t_far = inf;
  for (int i = 0; i < 3; ++i) {
    const double o = ray.origin[i], d = ray.direction[i];
    if (d == 0.0) {
      // 0 * inf would give NaN; a ray parallel to a slab is either always or never in it.
      if (o < lo_[i] || o > hi_[i]) return std::nullopt;
      continue;
    }
    double a = (lo_[i] - o) / d, b = (hi_[i] - o) / d;
    if (a > b) std::swap(a, b);
    t_near = std::max(t_near, a);
    t_far = std::min(t_far, b);
  }
  if (t_near > t_far) return std::nullopt;
  if (range.contains(t_near)) return t_near;
  if (range.contains(t_far)) return t_far;
  return std::nullopt;
}

Vec3 Box::normal(const Vec3& p) const {
  // The axis whose face plane p is most outside of (least inside of) is the face
  // it lies on; this also gives a sensible answer slightly off the surface.
  int axis = 0;
  double best = -std::numeric_limits<double>::infinity();
  double sign = 1.0;
  for (int i = 0; i < 3; ++i) {
    const double below = lo_[i] - p[i], above = p[i] - hi_[i];
    const double s = std::max(below, above);
    if (s > best) {
      best = s;
      axis = i;
      sign = above >= below ? 1.0 : -1.0;
    }
  }
  Vec3 n;
  n[static_cast<std::size_t>(axis)] = sign;
  return n;
}

bool Box::inside(const Vec3& p) const {
  for (int i = 0; i < 3; ++i) {
    if (!(p[i] > lo_[i] && p[i] < hi_[i])) return false;
  }
  return true;
}

Bounds Box::bounds() const { return {lo_, hi_}; }

double Box::signed_distance(const Vec3& p) const {
  double outside = 0.0, inner = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double s = std::max(lo_[i] - p[i], p[i] - hi_[i]);
    if (s > 0) outside += s * s;
    inner = std::max(inner, s);
  }
  return outside > 0 ? std::sqrt(outside) : inner;
}

}  // namespace deflect
