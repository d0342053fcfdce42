#pragma once
// First hit of a deflected sight ray: straight parts are ordinary ray queries;
// curved parts are flattened, each chord is a query limited to that chord, and
// the hit is then refined onto the true curve (a root of the surface's signed
// distance along T(L(t))) so silhouettes and shading carry no facets.
#include <atomic>
#include <cstdint>
#include <optional>

#include "core/curved_ray.h"
#include "render/scene.h"

namespace deflect {

struct SurfaceHit {
  double t = 0;              // parameter on the straight sight ray
  std::uint32_t object = 0;
  Vec3 view_point;           // L(t), in the viewed (deformed) world
  Vec3 object_point;         // T_all(L(t)), on the undeformed surface
  Vec3 object_direction;     // unit direction of the (chord of the) ray there, in object space
  bool curved = false;       // found on a curved part
  HitDetail detail;          // the shape's own record of where (a mesh's triangle), for its normal
};

// The nearest hit of a ray or chord over the objects: its t (or fraction), object and detail.
struct ObjectHit {
  double t;
  std::uint32_t object;
  HitDetail detail;
};

// Per-thread buffers for tracing.
struct TraceScratch {
  CurvedRayScratch curved;
};

class Tracer {
 public:
  explicit Tracer(const Scene& scene);

  std::optional<SurfaceHit> first_hit(const Ray& ray, Interval range, const Tolerance& tolerance,
                                      TraceScratch& scratch) const;
  // first_hit for a ray the caller knows crosses no deflector's ball: straight
  // from end to end, so the same answer without splitting it into parts.
  std::optional<SurfaceHit> first_hit_straight(const Ray& ray, Interval range) const;
  // Whether anything lies on the (deflected) ray over `range`: whether
  // first_hit would find a hit (its chords, not refined onto the curve,
  // which only shading needs), asking the shapes for any hit, not the nearest.
  bool occluded(const Ray& ray, Interval range, const Tolerance& tolerance, TraceScratch& scratch) const;

  // Nearest hit of a straight ray over all objects.
  std::optional<ObjectHit> intersect_objects(const Ray& ray, Interval range) const;

  // Rays whose flattening hit the piece budget (the tolerance may not hold there).
  std::size_t truncated_rays() const { return truncated_.load(std::memory_order_relaxed); }

 private:
  // The first hit on a curved part, refined onto the curve.
  std::optional<SurfaceHit> hit_on_curved_part(const CurvedRay& curved, const RayPart& part,
                                               const Tolerance& tolerance, PieceBudget& budget) const;
  // occluded()'s parts: whether any object lies on them (shapes asked with
  // Shape::occludes, which need not find the nearest hit).
  bool straight_blocked(const Ray& ray, Interval range) const;
  bool curved_part_blocked(const CurvedRay& curved, const RayPart& part, const Tolerance& tolerance,
                           PieceBudget& budget) const;
  bool chord_blocked(const Vec3& a, const Vec3& b, Interval fraction) const;
  // The first hit on the chord from a to b, as the fraction of the way, and its object.
  std::optional<ObjectHit> intersect_chord(const Vec3& a, const Vec3& b, Interval fraction) const;
  // Both move t onto the curve and update `detail` to the hit they end on:
  // the crossing's barycentrics on the hit triangle, or refine_by_chords' last chord's hit.
  double refine_on_curve(const PartFlattener& curve, std::uint32_t object, double t, double t0, double t1,
                         HitDetail& detail) const;
  // `met`: whether the chords of the curve settled on the shape (else t may be
  // where a chord, not the curve, meets it).
  double refine_by_chords(const PartFlattener& curve, const Shape& shape, double t, double window,
                          HitDetail& detail, bool& met) const;
  std::optional<double> first_crossing_on_curve(const PartFlattener& curve, const Shape& shape, double lo, double hi,
                                                HitDetail& detail) const;

  const Scene& scene_;
  std::vector<Bounds> bounds_;      // the objects' shapes' boxes, in scene order
  std::vector<TargetBox> targets_;  // the same boxes: curved stretches clear of them need no chords
  std::vector<char> segments_;      // per object: its shape takes chords as segments (meshes)
  mutable std::atomic<std::size_t> truncated_{0};
};

}  // namespace deflect
