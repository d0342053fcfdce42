#pragma once
// The pinhole and orthographic cameras, with the exact conventions of the scene
// format: pixel (i, j), i from the left and j from the top, sample offset (sx, sy).
#include <cmath>

#include "core/ray.h"
#include "core/tolerance.h"

namespace deflect {

struct Camera {
  enum class Type { Perspective, Orthographic };
  Type type = Type::Perspective;
  Vec3 position{{0, 0, 5}};
  Vec3 look_at{{0, 0, 0}};
  Vec3 up{{0, 1, 0}};
  double fov = 40.0;     // vertical field of view in degrees (perspective)
  double height = 2.0;   // world units across the film's height (orthographic)

  // Half the film's height at unit distance (perspective) or in world units (orthographic).
  double half_extent() const {
    return type == Type::Perspective ? std::tan(fov * 0.5 * 3.14159265358979323846 / 180.0)
                                     : height * 0.5;
  }

  // Ray through film position (px, py) = (i + sx, j + sy) on a width x height film.
  Ray generate(double px, double py, int width, int height_px) const {
    const Vec3 f = normalize(look_at - position);
    const Vec3 r = normalize(cross(f, up));
    const Vec3 u = cross(r, f);
    const double e = half_extent();
    const double x = (2.0 * px / width - 1.0) * e * width / height_px;
    const double y = (1.0 - 2.0 * py / height_px) * e;
    if (type == Type::Orthographic) return {position + r * x + u * y, f};
    return {position, normalize(f + r * x + u * y)};
  }

  // The default flattening tolerance: a quarter of a pixel's footprint at the
  // distance where the curve is (perspective), or everywhere (orthographic).
  Tolerance default_tolerance(int height_px) const {
    const double pixel = 2.0 * half_extent() / height_px;
    if (type == Type::Orthographic) return {0.25 * pixel, 0.0};
    return {1e-9, 0.25 * pixel};
  }
};

}  // namespace deflect
