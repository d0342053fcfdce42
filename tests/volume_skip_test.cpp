// Empty-space skipping for dvr (the per-cell mask, the visible bricks, the
// clip to their box) must be invisible: a skipped sample is one the transfer
// table gives zero opacity, so the frame is the same, bit for bit, with and
// without skipping.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "render/camera.h"
#include "render/renderer.h"
#include "volume/cell_mask.h"
#include "volume/scene_volume.h"
#include "volume/volume_integrator.h"

namespace deflect {
namespace {

constexpr int kN = 40;

// Two blobs of different heights and a ripple, so the transfer function's
// bands cut the volume into thin shells with clear space between them.
std::shared_ptr<const VolumeGrid> blob_grid() {
  std::vector<float> v(static_cast<std::size_t>(kN) * kN * kN);
  for (int k = 0; k < kN; ++k)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) {
        const double x = (i - 15.0) / 9.0, y = (j - 20.0) / 10.0, z = (k - 18.0) / 8.0;
        const double x2 = (i - 27.0) / 6.0, y2 = (j - 14.0) / 7.0, z2 = (k - 25.0) / 6.0;
        const double f = 100.0 * std::exp(-(x * x + y * y + z * z)) + 70.0 * std::exp(-(x2 * x2 + y2 * y2 + z2 * z2)) +
                         4.0 * std::sin(0.7 * i + 0.3 * j) * std::cos(0.5 * k);
        v[static_cast<std::size_t>(i + kN * (j + kN * k))] = static_cast<float>(f);
      }
  Affine3 a;
  for (int d = 0; d < 3; ++d) a.linear(d, d) = 2.0 / (kN - 1);
  a.offset = splat<3>(-1.0);
  return std::make_shared<const VolumeGrid>(GridSize{kN, kN, kN}, std::move(v), a);
}

// Opaque only in two bands (a skin-like shell and a core), clear between.
VolumeSettings banded(bool skip) {
  VolumeSettings s;
  s.mode = VolumeMode::Dvr;
  s.transfer = TransferFunction({{0.0, {{0.9, 0.5, 0.3}}}, {100.0, {{1.0, 0.95, 0.8}}}},
                                {{20.0, 0.0}, {25.0, 0.15}, {30.0, 0.0}, {70.0, 0.0}, {85.0, 0.9}});
  s.step = 0.5;
  s.skip_empty = skip;
  return s;
}

TEST(CellMask, ClearCellsHoldOnlyZeroOpacity) {
  const auto grid = blob_grid();
  const SceneVolume volume(grid, banded(true));
  const CellMask& mask = volume.cell_mask();
  const TransferTable& table = volume.table();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  int clear = 0, shown = 0;
  for (int k = 0; k + 1 < kN; ++k)
    for (int j = 0; j + 1 < kN; ++j)
      for (int i = 0; i + 1 < kN; ++i) {
        const float cx = static_cast<float>(i) + 0.5f, cy = static_cast<float>(j) + 0.5f, cz = static_cast<float>(k) + 0.5f;
        // The bit is exactly "some value between the corners' least and largest has opacity".
        float lo = grid->at(i, j, k), hi = lo;
        for (int c = 1; c < 8; ++c) {
          const float v = grid->at(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2));
          lo = std::min(lo, v), hi = std::max(hi, v);
        }
        ASSERT_EQ(mask.visible(cx, cy, cz), table.any_opacity(lo, hi)) << i << " " << j << " " << k;
        if (mask.visible(cx, cy, cz)) {
          ++shown;
          continue;
        }
        ++clear;
        // Anywhere in a clear cell, corners and faces included, the sample has zero opacity.
        for (int s = 0; s < 16; ++s) {
          const float x = static_cast<float>(i) + (s == 0 ? 0.0f : s == 1 ? 1.0f : unit(rng));
          const float y = static_cast<float>(j) + (s == 0 ? 0.0f : s == 1 ? 1.0f : unit(rng));
          const float z = static_cast<float>(k) + (s == 0 ? 0.0f : s == 1 ? 1.0f : unit(rng));
          if (x > kN - 1 || y > kN - 1 || z > kN - 1) continue;
          // Points on a face belong to the cell the sampler picks; test only those it assigns here.
          if (std::min(static_cast<int>(x), kN - 2) != i || std::min(static_cast<int>(y), kN - 2) != j ||
              std::min(static_cast<int>(z), kN - 2) != k)
            continue;
          ASSERT_EQ(table.alpha(table.place(grid->sample(x, y, z))), 0.0f) << x << " " << y << " " << z;
        }
      }
  // The test means something only if both kinds are common.
  EXPECT_GT(clear, 5000);
  EXPECT_GT(shown, 2000);
  // A brick is visible exactly when one of its cells is.
  for (std::size_t b = 0; b < volume.bricks().count(); ++b) EXPECT_EQ(volume.brick_visible(b), mask.brick_any(b));
}

Scene skip_scene(bool skip, bool deflected, bool shaded) {
  Scene scene;
  scene.camera.position = {{0.7, 0.8, 3.9}};
  scene.camera.look_at = {};
  scene.camera.fov = 36;
  scene.film = {96, 96, 1};
  scene.lights.push_back({Light::Type::Directional, {}, {{-0.3, -0.5, -1.0}}, {{1, 1, 1}}});
  scene.lights.push_back({Light::Type::Directional, {}, {{0.8, -0.2, 0.3}}, {{0.3, 0.3, 0.35}}});
  if (deflected)
    scene.field = DeflectorField({{{{0.2, 0.0, 0.1}}, {{-0.25, 0.12, 0.05}}, 0.55}, {{{-0.3, -0.2, 0.0}}, {{0.0, 0.2, 0.1}}, 0.45}});
  VolumeSettings s = banded(skip);
  s.shading.enabled = shaded;
  scene.volumes.emplace_back(blob_grid(), s);
  return scene;
}

class SkipEmpty : public ::testing::TestWithParam<std::tuple<bool, bool>> {};

TEST_P(SkipEmpty, ChangesNoPixel) {
  const auto [deflected, shaded] = GetParam();
  const Image with = render(skip_scene(true, deflected, shaded), {});
  const Image without = render(skip_scene(false, deflected, shaded), {});
  ASSERT_EQ(with.rgba.size(), without.rgba.size());
  double covered = 0;
  std::size_t differing = 0;
  for (std::size_t k = 0; k < with.rgba.size(); ++k) {
    differing += with.rgba[k] != without.rgba[k] ? 1 : 0;
    if (k % 4 == 3) covered += with.rgba[k];
  }
  EXPECT_EQ(differing, 0u);
  EXPECT_GT(covered / with.pixel_count(), 0.05) << "the test volume barely shows";  // about 0.09
}

INSTANTIATE_TEST_SUITE_P(Cases, SkipEmpty, ::testing::Combine(::testing::Bool(), ::testing::Bool()),
                         [](const ::testing::TestParamInfo<std::tuple<bool, bool>>& p) {
                           return std::string(std::get<0>(p.param) ? "Deflected" : "Straight") +
                                  (std::get<1>(p.param) ? "Shaded" : "Unshaded");
                         });

// The renderer hands rays of tiles its cone test cleared to integrate_volumes
// as straight: for every ray that truly misses every ball (tested here by the
// line's distance to each centre), that must give the same layer, bit for
// bit, as the legs built through the CurvedRay.
TEST(SkipEmpty, StraightRaysNeedNoCurvedRay) {
  const Scene scene = skip_scene(true, true, true);
  const CameraRays camera(scene.camera, scene.film.width, scene.film.height);
  VolumeScratch a, b;
  int straight = 0, crossing = 0, showing = 0;
  for (int j = 0; j < scene.film.height; ++j)
    for (int i = 0; i < scene.film.width; ++i) {
      const Ray ray = camera.at(i + 0.5, j + 0.5);
      bool misses = true;
      for (const Deflector& d : scene.field.deflectors()) {
        const double t = std::max(0.0, dot(d.center - ray.origin, ray.direction));
        misses = misses && length(ray.at(t) - d.center) > d.radius;
      }
      if (!misses) {
        ++crossing;
        continue;
      }
      ++straight;
      const double far = std::numeric_limits<double>::infinity();
      const VolumeLayer full = integrate_volumes(scene, ray, far, scene.flattening_tolerance(), a, false);
      const VolumeLayer fast = integrate_volumes(scene, ray, far, scene.flattening_tolerance(), b, true);
      ASSERT_EQ(full.alpha, fast.alpha) << i << " " << j;
      for (int c = 0; c < 3; ++c) ASSERT_EQ(full.color[c], fast.color[c]) << i << " " << j;
      ASSERT_EQ(full.t_first, fast.t_first);
      showing += full.alpha > 0 ? 1 : 0;
    }
  EXPECT_GT(straight, 1000);  // both kinds of ray, and straight ones that meet the volume
  EXPECT_GT(crossing, 1000);
  EXPECT_GT(showing, 200);
}

// A transfer function that shows nothing: no brick is visible, the region is
// empty, and every ray must come back clear (an empty box clips nothing, so
// this takes its own test in the march).
TEST(SkipEmpty, InvisibleVolumeRendersNothing) {
  Scene scene = skip_scene(true, true, true);
  VolumeSettings s = banded(true);
  s.transfer = TransferFunction({{0.0, {{1, 1, 1}}}}, {{0.0, 0.0}, {100.0, 0.0}});
  scene.volumes.clear();
  scene.volumes.emplace_back(blob_grid(), s);
  EXPECT_TRUE(scene.volumes.front().region().is_empty());
  const Image image = render(scene, {});
  for (std::size_t k = 3; k < image.rgba.size(); k += 4) ASSERT_EQ(image.rgba[k], 0.0f);
}

}  // namespace
}  // namespace deflect
