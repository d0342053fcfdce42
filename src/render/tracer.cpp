#include "render/tracer.h"

#include <cmath>

namespace deflect {

std::optional<std::pair<double, std::uint32_t>> Tracer::intersect_objects(const Ray& ray,
                                                                          Interval range) const {
  std::optional<std::pair<double, std::uint32_t>> best;
  for (std::uint32_t i = 0; i < scene_.objects.size(); ++i) {
    const SceneObject& o = scene_.objects[i];
    // The box only rejects; the shape gets the full range, since its own
    // arithmetic may place a hit a rounding error outside the clipped one.
    if (o.bounds.clip(ray, range).empty()) continue;
    if (auto t = o.shape->intersect(ray, range)) {
      best = {*t, i};
      range.hi = *t;
    }
  }
  return best;
}

std::optional<SurfaceHit> Tracer::first_hit(const Ray& ray, Interval range, const Tolerance& tolerance,
                                            TraceScratch& scratch) const {
  if (scene_.field.empty()) {
    auto hit = intersect_objects(ray, range);
    if (!hit) return std::nullopt;
    const Vec3 p = ray.at(hit->first);
    return SurfaceHit{hit->first, hit->second, p, p, ray.direction, false};
  }
  const CurvedRay curved(scene_.field, ray, range, scratch.curved);
  for (const RayPart& part : curved.parts()) {
    if (part.curved) {
      if (auto hit = hit_on_curved_part(curved, part, tolerance, scratch)) return hit;
      continue;
    }
    if (auto hit = intersect_objects(ray, part.range)) {
      const Vec3 p = ray.at(hit->first);
      return SurfaceHit{hit->first, hit->second, p, p, ray.direction, false};
    }
  }
  return std::nullopt;
}

std::optional<SurfaceHit> Tracer::hit_on_curved_part(const CurvedRay& curved, const RayPart& part,
                                                     const Tolerance& tolerance,
                                                     TraceScratch& scratch) const {
  auto& poly = scratch.polyline;
  poly.clear();
  const FlattenStats stats = curved.flatten(part, tolerance, scene_.max_pieces_per_ray, poly);
  if (stats.truncated) truncated_.fetch_add(1, std::memory_order_relaxed);
  for (std::size_t k = 0; k + 1 < poly.size(); ++k) {
    const PolylineVertex& a = poly[k];
    const PolylineVertex& b = poly[k + 1];
    const Vec3 chord = b.q - a.q;
    const double len = length(chord);
    if (len <= 0) continue;
    // A sliver of overlap so a hit exactly on a shared vertex is not lost.
    const Ray piece{a.q, chord / len};
    const auto hit = intersect_objects(piece, {-1e-12 * len, len * (1 + 1e-12)});
    if (!hit) continue;
    const double s = std::clamp(hit->first / len, 0.0, 1.0);
    double t = a.t + s * (b.t - a.t);
    t = refine_on_curve(curved, hit->second, t, a.t, b.t);
    t = std::clamp(t, part.range.lo, part.range.hi);
    // The curve's direction at the hit, for shapes that re-derive their normal from a ray.
    const double dt = 1e-7 * (b.t - a.t) + 1e-12;
    Vec3 tangent = normalize(curved.point(t + dt) - curved.point(t - dt));
    if (!(length(tangent) > 0.5)) tangent = piece.direction;
    return SurfaceHit{t, hit->second, curved.ray().at(t), curved.point(t), tangent, true};
  }
  return std::nullopt;
}

// The chord hit is within the tolerance of the curve; move it onto the curve by
// finding the root of the surface's signed distance along q(t), bracketed by the
// piece's ends (or by the chord estimate), with the Illinois variant of regula
// falsi. Without a sign change the chord estimate stands: it is within tolerance.
double Tracer::refine_on_curve(const CurvedRay& curved, std::uint32_t object, double t, double t0,
                               double t1) const {
  const Shape& shape = *scene_.objects[object].shape;
  if (!shape.has_signed_distance()) return refine_by_chords(curved, shape, t, t1 - t0);
  const auto f = [&](double u) { return shape.signed_distance(curved.point(u)); };
  double lo = t0, hi = t1, f_lo = f(t0), f_hi = f(t1);
  if ((f_lo > 0) == (f_hi > 0)) {
    const double f_t = f(t);
    if ((f_lo > 0) != (f_t > 0)) {
      hi = t, f_hi = f_t;
    } else if ((f_t > 0) != (f_hi > 0)) {
      lo = t, f_lo = f_t;
    } else {
      return t;
    }
  }
  int side = 0;
  for (int it = 0; it < 100 && hi - lo > 1e-13 * (1.0 + std::abs(lo)); ++it) {
    const double m = f_lo == f_hi ? 0.5 * (lo + hi) : (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    const double mid = (m > lo && m < hi) ? m : 0.5 * (lo + hi);
    const double f_mid = f(mid);
    if (f_mid == 0) return mid;
    if ((f_mid > 0) == (f_lo > 0)) {
      lo = mid, f_lo = f_mid;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    } else {
      hi = mid, f_hi = f_mid;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (lo + hi);
}

// For shapes without a reliable inside/outside (open meshes): intersect the shape
// along ever shorter chords of the true curve centred on the current estimate.
// A chord of length 2w strays about w^2 |q''| / 2 from the curve, so shrinking w
// eightfold per round quickly reaches the curve.
double Tracer::refine_by_chords(const CurvedRay& curved, const Shape& shape, double t, double window) const {
  double w = 0.5 * window;
  for (int round = 0; round < 12 && w > 1e-12 * (1.0 + std::abs(t)); ++round) {
    const Vec3 qa = curved.point(t - w), qb = curved.point(t + w);
    const Vec3 chord = qb - qa;
    const double len = length(chord);
    if (!(len > 0)) break;
    const auto s = shape.intersect({qa, chord / len}, {0.0, len});
    if (!s) break;  // the estimate stands: it is within the flattening tolerance
    t = (t - w) + (*s / len) * (2 * w);
    w *= 0.125;
  }
  return t;
}

}  // namespace deflect
