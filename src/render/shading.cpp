#include "render/shading.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace deflect {

Vec3 object_normal(const Scene& scene, const SurfaceHit& hit) {
  const Shape& shape = *scene.objects[hit.object].shape;
  const double probe = 1e-6 * (1.0 + length(hit.object_point));
  return shape.normal_for(hit.detail, {hit.object_point - hit.object_direction * probe, hit.object_direction}, probe);
}

SurfaceSides surface_sides(const Scene& scene, const SurfaceHit& hit, const Vec3& object_normal,
                           const Vec3& view_direction) {
  Vec3 shading = object_normal;
  if (hit.curved) shading = scene.field.jacobian(hit.view_point).transposed() * shading;
  shading = normalize(shading);
  // Facing the viewer, as nearly every normal does: that side is the one seen.
  if (dot(shading, view_direction) <= 0) return {shading, shading};
  // Facing away: turned round, unless the surface is a mesh whose hit
  // triangle faces the viewer with it still on that triangle's side.
  const auto triangle = scene.objects[hit.object].shape->hit_triangle(hit.detail);
  Vec3 facet = triangle ? cross((*triangle)[1] - (*triangle)[0], (*triangle)[2] - (*triangle)[0]) : Vec3{};
  if (hit.curved) facet = scene.field.jacobian(hit.view_point).transposed() * facet;
  if (!(length_squared(facet) > 0)) return {-shading, -shading};  // not a mesh, or a degenerate triangle
  facet = normalize(facet);
  if (dot(facet, view_direction) > 0) facet = -facet;
  return {dot(shading, facet) < 0 ? -shading : shading, facet};
}

Vec3 shade(const Scene& scene, const Tracer& tracer, const SurfaceHit& hit, const Vec3& view_direction,
           TraceScratch& scratch) {
  const Material& m = scene.objects[hit.object].material;
  const Vec3 n_object = object_normal(scene, hit);
  const SurfaceSides sides = surface_sides(scene, hit, n_object, view_direction);
  const Vec3& n = sides.shading;
  // Look the solid texture up a hair towards +x, +y, +z: a face on a checker
  // boundary (a floor at y = 0, a box face at y = 1) would otherwise flicker
  // cell to cell with the hit's rounding, and this way it shows the cell that
  // floor() gives its exact points, as the documented formula does.
  const Shape& shape = *scene.objects[hit.object].shape;
  const Vec3 albedo = m.albedo(hit.object_point + splat<3>(1e-7 * (1.0 + length(hit.object_point))),
                               shape.color_for(hit.detail, hit.object_point));
  // Shadow rays leave from just above the apparent surface, scaled to the scene's size.
  // Shadow rays need the accuracy of the pixel they shade, not more: their
  // tolerance starts at the sight ray's tolerance at the hit. They leave from
  // above the apparent surface by more than that, so a chord of the shadow ray
  // cannot dip back under the surface it starts from.
  const Tolerance sight = scene.flattening_tolerance();
  const Tolerance shadow_tolerance{sight.at(hit.t), sight.per_distance};
  const double bias = 64e-6 * (1.0 + length(hit.view_point)) + (hit.curved ? 2.0 * shadow_tolerance.absolute : 0.0);
  const Vec3 origin = hit.view_point + sides.seen * bias;

  Vec3 color = albedo * m.ambient;
  for (const Light& light : scene.lights) {
    Vec3 to_light;
    double distance = std::numeric_limits<double>::infinity();
    Vec3 irradiance = light.intensity;
    if (light.type == Light::Type::Point) {
      // Distance and direction from the surface point itself: the shadow
      // ray's lifted origin would make the light's falloff depend on how far
      // the scene lies from the world's origin (the lift grows with |p|).
      to_light = light.position - hit.view_point;
      distance = length(to_light);
      if (distance <= 0) continue;
      to_light = to_light / distance;
      irradiance = irradiance / (distance * distance);
    } else {
      to_light = normalize(-light.direction);
    }
    const double cosine = dot(n, to_light);
    if (cosine <= 0) continue;
    // The shadow ray aims at the light from the lifted origin.
    Vec3 towards = to_light;
    double reach = std::numeric_limits<double>::infinity();
    if (light.type == Light::Type::Point) {
      reach = length(light.position - origin);
      if (reach > 0) towards = (light.position - origin) / reach;
    }
    if (reach > 0 && tracer.occluded({origin, towards}, {0.0, reach * (1 - 1e-9)}, shadow_tolerance, scratch)) continue;
    color += hadamard(albedo, irradiance) * (m.diffuse * cosine);
    if (m.specular > 0) {
      const Vec3 half = normalize(to_light - view_direction);
      color += irradiance * (m.specular * std::pow(std::max(0.0, dot(n, half)), m.shininess));
    }
  }
  return color;
}

}  // namespace deflect
