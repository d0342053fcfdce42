#include "render/tile_cull.h"

#include <algorithm>
#include <cmath>

namespace deflect {
namespace {

// Testing every ball costs two inverse trigonometric calls each, per tile: with
// many small fields the per-ray split (through the field's BVH) is the cheaper way.
constexpr std::size_t kMaxBalls = 16;

}  // namespace

bool film_rect_misses_fields(const DeflectorField& field, const Camera& camera, const CameraRays& rays, double x0,
                             double y0, double x1, double y1) {
  if (camera.type != Camera::Type::Perspective || field.size() > kMaxBalls) return false;
  const Ray corners[4] = {rays.at(x0, y0), rays.at(x1, y0), rays.at(x0, y1), rays.at(x1, y1)};
  const Vec3 axis =
      normalize(corners[0].direction + corners[1].direction + corners[2].direction + corners[3].direction);
  double cos_half = 1.0;
  for (const Ray& c : corners) cos_half = std::min(cos_half, dot(axis, c.direction));
  // A hair of slack in every angle below, for the rounding of the rays themselves.
  constexpr double kSlack = 1e-9;
  const double half = std::acos(std::clamp(cos_half, -1.0, 1.0)) + kSlack;
  if (!(half < 0.5)) return false;  // radians; tiles are a few pixels wide
  const Vec3 apex = corners[0].origin;
  for (const Deflector& d : field.deflectors()) {
    if (d.gravity == Vec3{}) continue;  // bends nothing; CurvedRay leaves it out too
    const Vec3 v = d.center - apex;
    const double dist = length(v);
    const double radius = d.radius * (1 + kSlack);
    if (!(dist > radius)) return false;  // the camera is in (or on) the ball
    const double phi = std::acos(std::clamp(dot(axis, v) / dist, -1.0, 1.0));
    if (!(phi > half + std::asin(radius / dist) + kSlack)) return false;
  }
  return true;
}

}  // namespace deflect
