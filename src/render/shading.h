#pragma once
#include "render/tracer.h"

namespace deflect {

// Outward unit normal of the undeformed surface at the hit's object point.
Vec3 object_normal(const Scene& scene, const SurfaceHit& hit);

// The normal that shades a hit and the side of the surface the viewer sees
// (where shadow rays leave from). Both are the normal of the apparent
// (deformed) surface {p : f(T(p)) = 0}, J(p)^T grad f(T(p)) normalised and
// turned to face the viewer, except where it faces away on a mesh: at a
// coarse mesh's silhouette the interpolated normal can face away while the
// hit triangle faces the viewer, and turning it round lit the surface from
// inside and started its shadow rays there. Then the side is the triangle's
// (through J^T on a curved hit), and the normal is turned round only if it
// is not on that side.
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
