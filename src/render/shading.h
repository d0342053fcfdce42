#pragma once
#include "render/tracer.h"

namespace deflect {

// Outward unit normal of the undeformed surface at the hit's object point.
Vec3 object_normal(const Scene& scene, const SurfaceHit& hit);

// Normal of the apparent (deformed) surface {p : f(T(p)) = 0} at a hit:
// J(p)^T grad f(T(p)), normalised, turned to face the viewer.
Vec3 apparent_normal(const Scene& scene, const SurfaceHit& hit, const Vec3& object_normal,
                     const Vec3& view_direction);

// The normal that shades a hit and the side of the surface the viewer sees.
// For most shapes both are apparent_normal. For a mesh, the side is the hit
// triangle's own (carried through J^T on a curved hit), and the shading
// normal, the interpolated one, is turned to that side: at a silhouette the
// interpolated normal can face away from the viewer while the triangle faces
// it, and turning it towards the viewer lit the surface from inside and
// started its shadow rays there.
struct SurfaceSides {
  Vec3 shading;
  Vec3 seen;
};
SurfaceSides surface_sides(const Scene& scene, const SurfaceHit& hit, const Vec3& object_normal,
                           const Vec3& view_direction);

// Lambert + Blinn-Phong from every light, with shadow rays traced through the
// deformed space exactly like sight rays.
Vec3 shade(const Scene& scene, const Tracer& tracer, const SurfaceHit& hit, const Vec3& view_direction,
           TraceScratch& scratch);

}  // namespace deflect
