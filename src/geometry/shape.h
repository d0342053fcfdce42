#pragma once
// Every object answers one question: the first hit on the segment [t0, t1] of a
// straight ray. The curved-ray code is built on it, so analytic shapes, implicit
// surfaces, CSG and (later) meshes are traced alike. Shapes form an open set
// (meshes, volumes and CSG nest), hence a virtual interface rather than a variant.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include "geometry/bounds.h"

namespace deflect {

// Where on a shape a hit lies, beyond its t: the primitive and the place on it,
// for shapes whose normal depends on them (a mesh's triangle and barycentrics),
// so shading need not find them again. Other shapes leave it unset.
struct HitDetail {
  static constexpr std::uint32_t kNone = 0xffffffffu;
  std::uint32_t primitive = kNone;
  double u = 0, v = 0;
};

struct ShapeHit {
  double t;  // as intersect() (or the fraction, as intersect_segment())
  HitDetail detail;
};

class Shape {
 public:
  virtual ~Shape() = default;

  // Smallest t in `range` where the ray meets the surface. `ray.direction` is unit length.
  virtual std::optional<double> intersect(const Ray& ray, Interval range) const = 0;
  // The same for the segment from a to b, as the fraction s of the way (a + s (b - a)),
  // s in `fraction`: the chords of curved rays. This default normalises and asks
  // intersect(); shapes that take any direction (meshes: Embree does) skip the
  // square root and divisions, which sit on every chord's path. Nothing for a == b.
  virtual std::optional<double> intersect_segment(const Vec3& a, const Vec3& b, Interval fraction) const;
  // intersect() and intersect_segment() with the hit's detail, for normal_for().
  virtual std::optional<ShapeHit> intersect_hit(const Ray& ray, Interval range) const {
    if (const auto t = intersect(ray, range)) return ShapeHit{*t, {}};
    return std::nullopt;
  }
  virtual std::optional<ShapeHit> intersect_segment_hit(const Vec3& a, const Vec3& b, Interval fraction) const {
    if (const auto s = intersect_segment(a, b, fraction)) return ShapeHit{*s, {}};
    return std::nullopt;
  }
  // Whether the surface meets the ray anywhere in `range`, and the same for a
  // segment: intersect()'s answer without the nearest hit, which shadow rays
  // do not need and a shape that may stop at any hit (a mesh) finds sooner.
  virtual bool occludes(const Ray& ray, Interval range) const { return intersect(ray, range).has_value(); }
  virtual bool occludes_segment(const Vec3& a, const Vec3& b, Interval fraction) const {
    return intersect_segment(a, b, fraction).has_value();
  }
  // Whether intersect_segment takes the segment as it is. For shapes that do not,
  // a caller asking several shapes about one chord normalises it once itself.
  virtual bool takes_segments() const { return false; }
  // Outward unit normal at a point on (or very near) the surface.
  virtual Vec3 normal(const Vec3& p) const = 0;
  // Whether p lies inside the solid (for CSG and references). Open surfaces
  // such as planes call the side opposite the normal "inside".
  virtual bool inside(const Vec3& p) const = 0;
  // A box holding the surface; Bounds::infinite() for unbounded shapes.
  virtual Bounds bounds() const = 0;
  // Estimate of the signed distance to the surface: negative inside, zero on it,
  // close to the Euclidean distance near it. CSG needs it to tell which child a
  // surface point belongs to without remembering anything from intersect().
  // The default only probes inside() along normal(); closed forms override it.
  virtual double signed_distance(const Vec3& p) const;
  // Whether signed_distance() has a reliable sign on both sides of the surface:
  // the tracer then refines curved hits by its root. Open meshes say no.
  virtual bool has_signed_distance() const { return true; }
  // Whether the shape bounds a solid, so inside() and the sign of
  // signed_distance() hold everywhere: what voxelizing needs. Closed meshes
  // do (though the tracer treats every mesh as open: has_signed_distance()).
  virtual bool has_inside() const { return has_signed_distance(); }
  // Outward unit normal where `ray` meets the surface at t (a hit of intersect()).
  // Shapes whose normal depends on the primitive hit (meshes, with interpolated
  // normals) re-derive it from the ray; the rest use normal(p).
  virtual Vec3 normal_at(const Ray& ray, double t) const { return normal(ray.at(t)); }
  // normal_at() for a hit whose detail an intersect_*hit() call gave (or left
  // unset): a shape that reads its normal off the detail need not query again.
  virtual Vec3 normal_for(const HitDetail& /*detail*/, const Ray& ray, double t) const { return normal_at(ray, t); }
  // The flat primitive a hit's detail names, as its three corners (Embree's
  // order: barycentrics (u, v) weight the second and third), for shapes made
  // of triangles: the tracer refines a curved hit onto that triangle's plane.
  virtual std::optional<std::array<Vec3, 3>> hit_triangle(const HitDetail& /*detail*/) const { return std::nullopt; }
  // The surface's own colour at a hit, for shapes that carry one (a mesh
  // file's materials); otherwise the object's material colour applies.
  virtual std::optional<Vec3> color_for(const HitDetail& /*detail*/, const Vec3& /*object_point*/) const {
    return std::nullopt;
  }
};

// The segment from a to b as the unit ray along it and its length, for
// shapes that take unit rays: the fraction s of the way is t = s * length.
// Shape::intersect_segment's default uses it; so does a caller that asks
// several such shapes about one chord, working it out once.
struct UnitSegment {
  Ray ray;
  double length = 0;  // 0 (and no direction) where a == b

  static UnitSegment of(const Vec3& a, const Vec3& b);
  // shape.intersect() on the segment's `fraction`, as the fraction of the way.
  std::optional<double> intersect(const Shape& shape, Interval fraction) const;
  // shape.occludes() on the segment's `fraction`.
  bool occludes(const Shape& shape, Interval fraction) const {
    return shape.occludes(ray, {fraction.lo * length, fraction.hi * length});
  }
};

using ShapePtr = std::unique_ptr<Shape>;

}  // namespace deflect
