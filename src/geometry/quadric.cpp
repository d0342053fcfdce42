#include "geometry/quadric.h"

#include <algorithm>
#include <cmath>

#include "geometry/polynomial.h"

namespace deflect {

Quadric::Quadric(const std::array<double, 10>& k, std::optional<Bounds> clip) : c_(k[9]), clip_(clip) {
  a_.m = {{{k[0], 0.5 * k[3], 0.5 * k[4]}, {0.5 * k[3], k[1], 0.5 * k[5]}, {0.5 * k[4], 0.5 * k[5], k[2]}}};
  b_ = Vec3{{0.5 * k[6], 0.5 * k[7], 0.5 * k[8]}};
}

double Quadric::value(const Vec3& p) const { return dot(p, a_ * p) + 2.0 * dot(b_, p) + c_; }

Vec3 Quadric::gradient(const Vec3& p) const { return 2.0 * (a_ * p + b_); }

bool Quadric::in_clip(const Vec3& p) const {
  if (!clip_) return true;
  for (int i = 0; i < 3; ++i) {
    if (p[i] < clip_->lo[i] || p[i] > clip_->hi[i]) return false;
  }
  return true;
}

std::optional<double> Quadric::intersect(const Ray& ray, Interval range) const {
  if (clip_) {
    if (clip_->is_empty()) return std::nullopt;  // Bounds::clip does not reject empty boxes
    range = clip_->clip(ray, range);
    if (range.empty()) return std::nullopt;
  }
  // Restart the ray at a finite range start (the box entry when clipped) so that a
  // distant origin does not swamp the coefficients. F(o + s d) = qa s^2 + 2 qb s + qc.
  const double shift = std::isfinite(range.lo) ? range.lo : 0.0;
  const Vec3 o = ray.at(shift);
  const Vec3 ad = a_ * ray.direction;
  const double qa = dot(ray.direction, ad);
  const double qb = dot(o, ad) + dot(b_, ray.direction);
  const double qc = value(o);
  for (double s : solve_quadratic(qa, 2.0 * qb, qc)) {
    const double t = std::clamp(shift + s, range.lo, range.hi);
    if (s >= range.lo - shift && s <= range.hi - shift) return t;
  }
  return std::nullopt;
}

Vec3 Quadric::normal(const Vec3& p) const { return normalize(gradient(p)); }

bool Quadric::inside(const Vec3& p) const { return value(p) < 0.0 && in_clip(p); }

Bounds Quadric::bounds() const { return clip_ ? *clip_ : Bounds::infinite(); }

double Quadric::signed_distance(const Vec3& p) const {
  // F / |grad F| is the first-order distance to the surface; outside the clip box
  // the surface is at least as far as the box is.
  const double g = length(gradient(p));
  const double f = value(p);
  const double d = g > 0.0 ? f / g : (f == 0.0 ? 0.0 : std::copysign(1e300, f));
  if (!clip_) return d;
  double out = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double s = std::max(clip_->lo[i] - p[i], p[i] - clip_->hi[i]);
    if (s > 0) out += s * s;
  }
  return out > 0 ? std::max(std::abs(d), std::sqrt(out)) : d;
}

}  // namespace deflect
