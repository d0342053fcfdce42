#include "render/tracer.h"

#include <cmath>

namespace deflect {

std::optional<std::pair<double, std::uint32_t>> Tracer::intersect_objects(const Ray& ray,
                                                                          Interval range) const {
  std::optional<std::pair<double, std::uint32_t>> best;
  for (std::uint32_t i = 0; i < scene_.objects.size(); ++i) {
    const SceneObject& o = scene_.objects[i];
    const Interval clipped = o.bounds.clip(ray, range);
    if (clipped.empty()) continue;
    if (auto t = o.shape->intersect(ray, clipped)) {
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
    return SurfaceHit{hit->first, hit->second, p, p, false};
  }
  const CurvedRay curved(scene_.field, ray, range, scratch.curved);
  for (const RayPart& part : curved.parts()) {
    if (part.curved) {
      if (auto hit = hit_on_curved_part(curved, part, tolerance, scratch)) return hit;
      continue;
    }
    if (auto hit = intersect_objects(ray, part.range)) {
      const Vec3 p = ray.at(hit->first);
      return SurfaceHit{hit->first, hit->second, p, p, false};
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
    t = refine_on_curve(curved, hit->second, t, b.t - a.t);
    t = std::clamp(t, part.range.lo, part.range.hi);
    return SurfaceHit{t, hit->second, curved.ray().at(t), curved.point(t), true};
  }
  return std::nullopt;
}

// Newton-like refinement with chords: intersect the object along a short chord
// of the true curve around t, move t to the hit and shrink the chord. The chord
// error falls with the square of its length, so a few rounds reach the curve.
double Tracer::refine_on_curve(const CurvedRay& curved, std::uint32_t object, double t,
                               double window) const {
  const SceneObject& o = scene_.objects[object];
  double w = 0.5 * window;
  for (int round = 0; round < 8 && w > 1e-13 * (1.0 + std::abs(t)); ++round) {
    const double lo = t - w, hi = t + w;
    const Vec3 qa = curved.point(lo), qb = curved.point(hi);
    const Vec3 chord = qb - qa;
    const double len = length(chord);
    if (len <= 0) break;
    const Ray piece{qa, chord / len};
    const auto s = o.shape->intersect(piece, {-0.5 * len, 1.5 * len});
    if (!s) break;
    const double next = lo + (*s / len) * (hi - lo);
    const double step = std::abs(next - t);
    t = next;
    w = std::max(std::min(0.25 * w, 4.0 * step), 1e-14 * (1.0 + std::abs(t)));
  }
  return t;
}

}  // namespace deflect
