// Volumes and surfaces in one frame: a surface hit ends the volume integration
// at its depth, alpha is the accumulated opacity, colours are composited over
// the background.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry/box.h"
#include "render/renderer.h"
#include "volume/volume_integrator.h"

namespace deflect {
namespace {

constexpr double kAlpha = 0.1;  // per voxel-length
constexpr double kVoxel = 0.1;

// Constant material over x, y in [-1, 1] and z in [z0, 1], voxels of kVoxel.
SceneVolume slab(double z0) {
  const int n = 21, nz = static_cast<int>(std::lround((1 - z0) / kVoxel)) + 1;
  Affine3 a;
  for (int k = 0; k < 3; ++k) a.linear(k, k) = kVoxel;
  a.offset = {{-1, -1, z0}};
  auto grid = std::make_shared<const VolumeGrid>(GridSize{n, n, nz}, std::vector<float>(static_cast<std::size_t>(n * n * nz), 1.0f), a);
  VolumeSettings s;
  s.transfer = TransferFunction({{1.0, {{0.2, 0.6, 1.0}}}}, {{1.0, kAlpha}});
  s.shading.enabled = false;
  return SceneVolume(grid, s);
}

Scene scene_with(double z0, bool box) {
  Scene scene;
  scene.camera.type = Camera::Type::Orthographic;
  scene.camera.position = {{0, 0, 5}};
  scene.camera.height = 3;
  scene.film = {30, 30, 1};
  scene.background = {{0.5, 0.25, 0.0}};
  scene.lights.push_back({Light::Type::Directional, {}, {{0, 0, -1}}, {{1, 1, 1}}});
  if (box) {
    SceneObject o;
    o.shape = std::make_unique<Box>(Vec3{{-0.5, -0.5, -1.5}}, Vec3{{0.5, 0.5, 0.0}});
    scene.objects.push_back(std::move(o));
  }
  scene.volumes.push_back(slab(z0));
  return scene;
}

TEST(VolumeComposite, SurfaceEndsTheIntegrationAndAlphaIsTheOpacity) {
  const Image full = render(scene_with(-1.0, true), {});
  const Image front = render(scene_with(0.0, true), {});  // only the material in front of the box
  const Image bare = render(scene_with(-1.0, false), {});
  const auto px = [](const Image& im, int i, int j) { return im.pixel(i, j); };
  // Centre pixels see the box: what lies behind its face must not matter.
  for (int c = 0; c < 4; ++c) EXPECT_FLOAT_EQ(px(full, 15, 15)[c], px(front, 15, 15)[c]) << c;
  EXPECT_FLOAT_EQ(px(full, 15, 15)[3], 1.0f);
  // Two units of material in front of the background: alpha = 1 - (1 - a)^(2 / voxel).
  const double a = 1 - std::pow(1 - kAlpha, 2.0 / kVoxel);
  EXPECT_NEAR(px(full, 6, 15)[3], a, 1e-4);
  EXPECT_NEAR(px(front, 6, 15)[3], 1 - std::pow(1 - kAlpha, 1.0 / kVoxel), 1e-4);
  // Colour: the premultiplied material over the background.
  const double expected[3] = {0.2 * a + 0.5 * (1 - a), 0.6 * a + 0.25 * (1 - a), 1.0 * a};
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(px(full, 6, 15)[c], expected[c], 1e-4) << c;
  // Without the box the centre shows the whole slab, like the sides.
  EXPECT_NEAR(px(bare, 15, 15)[3], a, 1e-4);
  // Outside the volume: the background, transparent.
  EXPECT_FLOAT_EQ(px(full, 0, 0)[3], 0.0f);
  EXPECT_FLOAT_EQ(px(full, 0, 0)[0], 0.5f);
}

// A homogeneous slab shows 1 - (1 - alpha)^(L / voxel) for the length L each
// ray runs through it, wherever the sample lattice falls against its faces,
// and so does the stretch in front of a surface inside it: the first and last
// samples stand for the partial steps at the ends (a whole step each put the
// opacity up to 0.03 off, by the camera's distance alone).
TEST(VolumeComposite, SlabOpacityFollowsThePathLengthWhereverTheLatticeFalls) {
  for (const double tilt : {0.0, 30.0, 40.0}) {                   // degrees from the slab's normal
    for (const double eye : {5.0, 5.013, 5.031, 5.047, 5.071}) {  // phases of the lattice
      for (const double face : {2.0, 0.0237, -0.4419}) {          // z of a black box's top; 2: no box
        SCOPED_TRACE(::testing::Message() << "tilt " << tilt << ", eye " << eye << ", face " << face);
        const double c = std::cos(tilt * M_PI / 180), sn = std::sin(tilt * M_PI / 180);
        Scene scene = scene_with(-1.0, false);
        scene.camera.position = {{0, eye * sn, eye * c}};
        scene.camera.up = {{0, c, -sn}};
        scene.camera.height = 0.4;
        scene.film = {4, 4, 1};
        scene.lights.clear();  // the box is black, the slab unshaded
        if (face < 1) {
          SceneObject o;
          o.shape = std::make_unique<Box>(Vec3{{-3, -3, -3}}, Vec3{{3, 3, face}});
          o.material.color = {{0, 0, 0}};
          scene.objects.push_back(std::move(o));
        }
        const Image image = render(scene, {});
        // The centre rays cross z from 1 down to -1 (or to the face) at |y| < 0.9, inside the slab.
        const double length = (1 - (face < 1 ? face : -1.0)) / c;
        const double expected = 1 - std::pow(1 - kAlpha, length / kVoxel);
        const float* px = image.pixel(2, 2);
        if (face < 1) {
          EXPECT_FLOAT_EQ(px[3], 1.0f);
          EXPECT_NEAR(px[2], expected, 2e-4);  // blue 1.0: the slab's opacity over black
        } else {
          EXPECT_NEAR(px[3], expected, 2e-4);
        }
      }
    }
  }
}

// An iso-surface a fraction of a step in front of a surface still shows: the
// stretch from the last sample to the surface hit is searched too.
TEST(VolumeComposite, IsoSurfaceJustInFrontOfASurfaceShows) {
  // Values rising with z, over z in [-1, 1]; the box's face is at z = 0.
  const int n = 21;
  std::vector<float> ramp(static_cast<std::size_t>(n * n * n));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) ramp[static_cast<std::size_t>((k * n + j) * n + i)] = static_cast<float>(-1 + k * kVoxel);
  Affine3 a;
  for (int k = 0; k < 3; ++k) a.linear(k, k) = kVoxel;
  a.offset = {{-1, -1, -1}};
  for (const double eye : {5.0, 5.013, 5.031}) {       // three phases of the sample lattice against the face
    for (const double iso : {0.004, 0.02, 0.045, -0.02}) {  // z of the iso-surface; the last one is behind the face
      SCOPED_TRACE(::testing::Message() << "eye " << eye << ", iso at z = " << iso);
      Scene scene = scene_with(-1.0, true);
      scene.camera.position = {{0, 0, eye}};
      VolumeSettings v;
      v.mode = VolumeMode::Iso;
      v.iso_value = iso;
      v.transfer = TransferFunction({{-1.0, {{0, 0, 1}}}, {1.0, {{0, 0, 1}}}}, {{-1.0, 1.0}, {1.0, 1.0}});
      scene.volumes = {};
      scene.volumes.emplace_back(std::make_shared<const VolumeGrid>(GridSize{n, n, n}, ramp, a), v);
      const Image image = render(scene, {});
      const auto centre = image.pixel(15, 15);  // a view into the image
      // What it must show: the iso-surface alone, or (behind the face) the box alone.
      Scene alone = scene_with(-1.0, iso < 0);
      alone.camera = scene.camera;
      if (iso < 0) alone.volumes = {};
      else alone.volumes = std::move(scene.volumes);
      const Image reference = render(alone, {});
      const auto expected = reference.pixel(15, 15);
      EXPECT_FLOAT_EQ(centre[3], 1.0f);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(centre[c], expected[c], 1e-5) << c;
    }
  }
}


// The first crossing of the iso-value is found wherever it lies inside the
// box: also in the part of a step between the box's entry and the first
// sample, and between the last sample and the exit. Values fall linearly
// with z, v = 8 - z over z in [0, 8], so the iso-surface is the plane
// z = 8 - iso, and trilinear interpolation of a linear ramp is exact. It
// must be hit at that depth for every phase of the lattice against the faces
// (the camera's distance), a fraction of a step inside either face, from
// outside the box and from an eye inside it, and in both directions along z.
// (With the first sample's side taken as the start, and nothing searched past
// the last sample, these showed or not by the camera's distance alone.)
TEST(VolumeComposite, IsoCrossingsWithinAStepOfTheBoxFacesShow) {
  const int n = 4, nz = 9;
  std::vector<float> ramp(static_cast<std::size_t>(n * n * nz));
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) ramp[static_cast<std::size_t>((k * n + j) * n + i)] = static_cast<float>(8 - k);
  Affine3 a;
  a.offset = {{-1.5, -1.5, 0.0}};
  const auto grid = std::make_shared<const VolumeGrid>(GridSize{n, n, nz}, ramp, a);
  struct Case {
    double eye, dir, iso;  // the eye's z, the ray's direction along z, the iso-value
  };
  std::vector<Case> cases;
  for (const double phase : {0.0, 0.1, 0.23, 0.37, 0.5, 0.61, 0.88, 0.97}) {
    for (const double iso : {0.03, 0.2, 7.8, 7.97}) {
      cases.push_back({20 + phase, -1, iso});   // from the front face down
      cases.push_back({-12 - phase, 1, iso});   // from the back face up
    }
    cases.push_back({4 + phase, 1, 0.2});     // from inside the region v >= iso out through it
    cases.push_back({4 + phase, -1, 7.8});    // from inside, into the region v >= iso
    cases.push_back({7.9 + 0.05 * phase, 1, 0.03});  // eye within a step of the far face
  }
  VolumeScratch scratch;
  for (const double step : {0.5, 1.0}) {
    for (const Case& c : cases) {
      SCOPED_TRACE(::testing::Message() << "step " << step << ", eye z " << c.eye << ", direction " << c.dir
                                        << ", iso " << c.iso);
      VolumeSettings v;
      v.mode = VolumeMode::Iso;
      v.iso_value = c.iso;
      v.step = step;
      v.transfer = TransferFunction({{0.0, {{1, 1, 1}}}}, {{0.0, 1.0}});
      Scene scene;
      scene.volumes.emplace_back(grid, v);
      const Ray ray{{{0.1, -0.2, c.eye}}, {{0, 0, c.dir}}};
      const VolumeLayer layer =
          integrate_volumes(scene, ray, std::numeric_limits<double>::infinity(), {1e-4, 0}, scratch);
      ASSERT_EQ(layer.alpha, 1.0);
      EXPECT_NEAR(ray.at(layer.t_first)[2], 8 - c.iso, 1e-5);
    }
  }
  // A face is no iso-surface: a value beyond all the volume's is never hit.
  VolumeSettings v;
  v.mode = VolumeMode::Iso;
  v.iso_value = 8.5;
  v.transfer = TransferFunction({{0.0, {{1, 1, 1}}}}, {{0.0, 1.0}});
  Scene scene;
  scene.volumes.emplace_back(grid, v);
  for (const double dir : {-1.0, 1.0}) {
    const Ray ray{{{0.1, -0.2, 4 - 16 * dir}}, {{0, 0, dir}}};
    EXPECT_EQ(integrate_volumes(scene, ray, std::numeric_limits<double>::infinity(), {1e-4, 0}, scratch).alpha, 0.0);
  }
}

}  // namespace
}  // namespace deflect
