// CameraRays works a camera's frame out once per film; its rays must be bit
// for bit those of the per-ray formula of the scene format, written out here
// independently, for both camera types and a skewed, off-axis camera.
#include <gtest/gtest.h>

#include "render/camera.h"

namespace deflect {
namespace {

Ray from_scratch(const Camera& c, double px, double py, int width, int height) {
  const Vec3 f = normalize(c.look_at - c.position);
  const Vec3 r = normalize(cross(f, c.up));
  const Vec3 u = cross(r, f);
  const double e = c.half_extent();
  const double x = (2.0 * px / width - 1.0) * e * width / height;
  const double y = (1.0 - 2.0 * py / height) * e;
  if (c.type == Camera::Type::Orthographic) return {c.position + r * x + u * y, f};
  return {c.position, normalize(f + r * x + u * y)};
}

TEST(CameraRays, SameRaysAsThePerRayFormula) {
  Camera c;
  c.position = {{620, 210, 60}};
  c.look_at = {{0, -12, 10}};
  c.up = {{0.1, 0, 1}};
  c.fov = 30;
  c.height = 7.5;
  for (const Camera::Type type : {Camera::Type::Perspective, Camera::Type::Orthographic}) {
    c.type = type;
    const int w = 37, h = 23;
    const CameraRays rays(c, w, h);
    for (int j = 0; j <= h; ++j)
      for (int i = 0; i <= w; ++i) {
        const double px = i + 0.37, py = j + 0.81;
        const Ray a = rays.at(px, py), b = from_scratch(c, px, py, w, h), g = c.generate(px, py, w, h);
        for (int k = 0; k < 3; ++k) {
          ASSERT_EQ(a.origin[k], b.origin[k]);
          ASSERT_EQ(a.direction[k], b.direction[k]);
          ASSERT_EQ(g.direction[k], b.direction[k]);
        }
      }
  }
}

}  // namespace
}  // namespace deflect
