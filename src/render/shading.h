#pragma once
#include "render/tracer.h"

namespace deflect {

// Outward unit normal of the undeformed surface at the hit's object point.
Vec3 object_normal(const Scene& scene, const SurfaceHit& hit);

// Normal of the apparent (deformed) surface {p : f(T(p)) = 0} at a hit:
// J(p)^T grad f(T(p)), normalised, turned to face the viewer.
Vec3 apparent_normal(const Scene& scene, const SurfaceHit& hit, const Vec3& object_normal,
                     const Vec3& view_direction);

// Lambert + Blinn-Phong from every light, with shadow rays traced through the
// deformed space exactly like sight rays.
Vec3 shade(const Scene& scene, const Tracer& tracer, const SurfaceHit& hit, const Vec3& view_direction,
           TraceScratch& scratch);

}  // namespace deflect
