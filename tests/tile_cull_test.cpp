// Film rectangles called clear of every field: no ray through them, corners and
// edges included, crosses a ball (checked by CurvedRay on dense samples); and
// rectangles holding a ray that does cross one are never called clear.
#include <gtest/gtest.h>

#include <random>

#include "core/curved_ray.h"
#include "render/tile_cull.h"

namespace deflect {
namespace {

bool has_curved_part(const DeflectorField& field, const Ray& ray, CurvedRayScratch& scratch) {
  const CurvedRay curved(field, ray, {0.0, std::numeric_limits<double>::infinity()}, scratch);
  for (const RayPart& p : curved.parts())
    if (p.curved) return true;
  return false;
}

TEST(TileCull, ClearRectanglesHoldNoCurvedRay) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-1.0, 1.0), radius(0.05, 0.6), unit(0.0, 1.0);
  int clear = 0, unclear = 0, unclear_with_curved = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Camera camera;
    camera.position = {{3 * u(rng), 3 * u(rng), 4 + u(rng)}};
    camera.look_at = {{0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)}};
    camera.fov = 30 + 20 * unit(rng);
    std::vector<Deflector> ds;
    for (int k = 0; k < 4; ++k) {
      Deflector d;
      d.center = {{1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng)}};
      d.radius = radius(rng);
      d.gravity = Vec3{{u(rng), u(rng), u(rng)}} * (0.3 * d.radius);
      ds.push_back(d);
    }
    if (trial % 5 == 0) ds[0].gravity = {};  // bends nothing: may lie anywhere
    const DeflectorField field(ds);
    const int width = 160, height = 120;
    const CameraRays rays(camera, width, height);
    CurvedRayScratch scratch;
    for (int y0 = 0; y0 < height; y0 += 8)
      for (int x0 = 0; x0 < width; x0 += 8) {
        const double x1 = x0 + 8, y1 = y0 + 8;
        const bool called_clear = film_rect_misses_fields(field, camera, rays, x0, y0, x1, y1);
        bool curved = false;
        for (int s = 0; s <= 16 && !curved; ++s)
          for (int t = 0; t <= 16 && !curved; ++t)
            curved = has_curved_part(field, rays.at(x0 + (x1 - x0) * s / 16.0, y0 + (y1 - y0) * t / 16.0), scratch);
        if (called_clear) {
          EXPECT_FALSE(curved) << "trial " << trial << " tile " << x0 << "," << y0;
          ++clear;
        } else {
          ++unclear;
          unclear_with_curved += curved;
        }
      }
  }
  EXPECT_GT(clear, 5000);
  EXPECT_GT(unclear_with_curved, 1000);
  // The cone test is conservative, not wasteful: most rectangles it keeps do hold a curved ray.
  EXPECT_GT(unclear_with_curved, unclear / 2);
}

TEST(TileCull, OrthographicCamerasAreNeverCulled) {
  Camera camera;
  camera.type = Camera::Type::Orthographic;
  const DeflectorField field(std::vector<Deflector>{{{{10, 10, 10}}, {{0, 0.1, 0}}, 0.5}});
  const CameraRays rays(camera, 64, 64);
  EXPECT_FALSE(film_rect_misses_fields(field, camera, rays, 0, 0, 16, 16));
}

}  // namespace
}  // namespace deflect
