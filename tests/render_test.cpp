// Renders checked against independent answers: a brute-force ray marcher written
// here for the box-bump silhouette, bit-identity for zero gravity, thread independence.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/curved_ray.h"
#include "render/renderer.h"
#include "render/tracer.h"
#include "scene/scene_loader.h"

namespace deflect {
namespace {

const char* kBoxBump = R"({
  "camera": {"type": "perspective", "position": [1.2, 0.6, 6], "look_at": [1.0, 0, 0], "up": [0, 1, 0], "fov": 30},
  "film": {"width": 96, "height": 72, "spp": 1},
  "objects": [{"type": "box", "min": [-1, -1, -1], "max": [1, 1, 1]}],
  "deflectors": [{"center": [1.3, 0.1, 0.1], "gravity": [-0.5, 0, 0], "radius": 0.8}]
})";

LoadedScene load(const std::string& text, std::vector<std::string> overrides = {}) {
  return load_scene_text(text, "test.json", ".", LoadOptions{false, std::move(overrides)});
}

// Independent reference: march the straight sight ray in tiny fixed steps, map
// each point by T written out here, and test whether it lies inside the box.
bool reference_covered(const Ray& ray) {
  const Vec3 c{{1.3, 0.1, 0.1}}, g{{-0.5, 0, 0}};
  const double R = 0.8;
  for (double t = 0; t < 14; t += 2e-4) {
    Vec3 p = ray.at(t);
    const double r2 = length_squared(p - c);
    if (r2 < R * R) p = p + g * std::pow(1 - r2 / (R * R), 2);
    if (std::abs(p[0]) <= 1 && std::abs(p[1]) <= 1 && std::abs(p[2]) <= 1) return true;
  }
  return false;
}

TEST(Render, BoxBumpCoverageMatchesBruteForceMarching) {
  const LoadedScene loaded = load(kBoxBump);
  const Scene& s = loaded.scene;
  const Image image = render(s, {});
  const int W = s.film.width, H = s.film.height;
  std::vector<int> ref(W * H);
  int inside_bump = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const Ray ray = s.camera.generate(i + 0.5, j + 0.5, W, H);
      ref[j * W + i] = reference_covered(ray);
      // Pixels the undeformed box would not cover: the bump itself.
      bool box = false;
      for (double t = 0; t < 14 && !box; t += 2e-3) {
        const Vec3 p = ray.at(t);
        box = std::abs(p[0]) <= 1 && std::abs(p[1]) <= 1 && std::abs(p[2]) <= 1;
      }
      inside_bump += ref[j * W + i] && !box;
    }
  EXPECT_GT(inside_bump, 40) << "the reference shows no bump; the test scene is wrong";

  int mismatches = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const bool covered = image.rgba[(j * W + i) * 4 + 3] > 0.5f;
      if (covered == static_cast<bool>(ref[j * W + i])) continue;
      ++mismatches;
      // A disagreement may only sit on the reference's silhouette.
      bool edge = false;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int x = std::clamp(i + di, 0, W - 1), y = std::clamp(j + dj, 0, H - 1);
          edge = edge || ref[y * W + x] != ref[j * W + i];
        }
      EXPECT_TRUE(edge) << "pixel " << i << "," << j << " disagrees away from the silhouette";
    }
  EXPECT_LE(mismatches, 3);
}

TEST(Render, ZeroGravityDeflectorIsBitIdenticalToNone) {
  const std::string plain = R"({
    "film": {"width": 48, "height": 40, "spp": 2},
    "camera": {"position": [3, 2, 5], "look_at": [0, 0, 0]},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1,
                 "material": {"checker": {"scale": 0.3}, "specular": 0.4}},
                {"type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0]}],
    "lights": [{"type": "point", "position": [4, 5, 3], "intensity": [40, 40, 40]}])";
  const Image without = render(load(plain + "}").scene, {});
  const Image with = render(
      load(plain + R"(, "deflectors": [{"center": [0.5, 0.5, 0.5], "gravity": [0, 0, 0], "radius": 1.2}]})").scene,
      {});
  ASSERT_EQ(without.rgba.size(), with.rgba.size());
  EXPECT_EQ(0, std::memcmp(without.rgba.data(), with.rgba.data(), with.rgba.size() * sizeof(float)));
}

TEST(Render, SameBytesForAnyThreadCount) {
  const LoadedScene loaded = load(kBoxBump, {"film/spp=3"});
  const Image one = render(loaded.scene, {1, false});
  const Image two = render(loaded.scene, {2, false});
  const Image many = render(loaded.scene, {7, false});
  EXPECT_EQ(0, std::memcmp(one.rgba.data(), two.rgba.data(), one.rgba.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(one.rgba.data(), many.rgba.data(), one.rgba.size() * sizeof(float)));
}

// A curved ray through a torus crosses it up to four times, and a piece of
// it can hold more than one crossing: refinement must land on the first,
// next to the chord's hit. (Bracketed by the piece's ends, it found the far
// tube, hidden behind the near one, in 11 pixels of 32 x 32, and the near
// tube's inside in 4.) Reference: the torus's implicit function along the
// true curve, written out here, marched in steps of 1e-3 and bisected.
TEST(Render, CurvedHitsOnATorusAreTheFirstCrossing) {
  const LoadedScene s = load(R"({"camera": {"position": [0, 1.2, 5], "look_at": [0, 0, 0], "fov": 30},
      "film": {"width": 32, "height": 32},
      "objects": [{"type": "torus", "center": [0, 0, 0], "axis": [0, 1, 0], "major_radius": 1, "minor_radius": 0.3}],
      "deflectors": [{"center": [0, 0, 0], "gravity": [0.05, 0, 0], "radius": 2.5}]})");
  const auto field = [](const Vec3& p) {  // the deflector, then the torus's function
    const double r2 = length_squared(p), w = 1 - r2 / (2.5 * 2.5);
    const Vec3 q = r2 < 2.5 * 2.5 ? p + Vec3{{0.05 * w * w, 0, 0}} : p;
    const double ring = std::sqrt(q[0] * q[0] + q[2] * q[2]) - 1.0;
    return ring * ring + q[1] * q[1] - 0.3 * 0.3;
  };
  const Tracer tracer(s.scene);
  TraceScratch scratch;
  int hits = 0, wrong = 0;
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 32; ++i) {
      const Ray ray = s.scene.camera.generate(i + 0.5, j + 0.5, 32, 32);
      std::optional<double> want;
      for (double t = 3; t < 8 && !want; t += 1e-3)
        if (field(ray.at(t)) > 0 && field(ray.at(t + 1e-3)) <= 0) {
          double lo = t, hi = t + 1e-3;
          for (int k = 0; k < 60; ++k) (field(ray.at(0.5 * (lo + hi))) > 0 ? lo : hi) = 0.5 * (lo + hi);
          want = lo;
        }
      const auto got = tracer.first_hit(ray, {}, s.scene.flattening_tolerance(), scratch);
      if (!want || !got) continue;  // silhouettes: coverage is tested elsewhere
      ++hits;
      wrong += std::abs(got->t - *want) > 1e-3;
    }
  EXPECT_GT(hits, 250);
  EXPECT_LE(wrong, 1) << "of " << hits << " pixels that hit";
}

// A point light's irradiance is intensity / d^2 from the surface point, the
// same wherever the scene lies: it was measured from the shadow ray's lifted
// origin, whose lift grows with the distance from the world's origin (at
// x = 1000 this pixel came out 1.64 instead of 0.8).
TEST(Render, PointLightFalloffDoesNotDependOnWhereTheSceneLies) {
  for (const double x : {0.0, 10.0, 100.0, 1000.0, 1e5}) {
    SCOPED_TRACE(x);
    const LoadedScene s = load(fmt::format(R"({{"camera": {{"type": "orthographic", "position": [{0}, 0, 5],
        "look_at": [{0}, 0, 0], "up": [0, 1, 0], "height": 2}}, "film": {{"width": 1, "height": 1}},
        "objects": [{{"type": "plane", "point": [{0}, 0, 0], "normal": [0, 0, 1],
          "material": {{"color": [1, 1, 1], "ambient": 0, "diffuse": 1, "specular": 0}}}}],
        "lights": [{{"type": "point", "position": [{0}, 0, 0.2], "intensity": [0.04, 0.04, 0.04]}}]}})", x));
    const Image image = render(s.scene, {1, false});
    EXPECT_NEAR(image.rgba[0], 1.0, 1e-6) << "0.04 / 0.2^2, straight above";
  }
}

// An eye exactly on a surface does not see that surface at t = 0: a camera
// in the plane y = 0 saw the plane in every pixel, one on a sphere looking
// out saw the sphere. Just inside, the surface around it still shows.
TEST(Render, AnEyeOnASurfaceSeesPastIt) {
  const auto coverage = [](const std::string& scene) {
    const Image image = render(load(scene).scene, {1, false});
    double covered = 0;
    for (std::size_t k = 3; k < image.rgba.size(); k += 4) covered += image.rgba[k];
    return covered / (image.rgba.size() / 4);
  };
  // In the plane, looking along it at a sphere resting above: only the sphere shows.
  const double in_plane = coverage(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40},
      "film": {"width": 48, "height": 35}, "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0]},
      {"type": "sphere", "center": [0, 0.5, 0], "radius": 0.4}]})");
  EXPECT_GT(in_plane, 0.01);
  EXPECT_LT(in_plane, 0.1);
  // On the unit sphere, looking out: nothing; a hair inside: the sphere everywhere.
  EXPECT_EQ(coverage(R"({"camera": {"position": [0, 0, 1], "look_at": [0, 0, 2], "fov": 40}, "film": {"width": 16, "height": 12},
      "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}]})"), 0.0);
  EXPECT_EQ(coverage(R"({"camera": {"position": [0, 0, 0.999999], "look_at": [0, 0, 2], "fov": 40},
      "film": {"width": 16, "height": 12}, "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}]})"), 1.0);
}

// A pixel's samples: inside the pixel, one in each of spp equal columns once
// the pixel's shift is undone (the first coordinate of a Hammersley set), and
// the same whether the shift is worked out per sample or once per pixel.
TEST(Render, SampleOffsetsAreStratifiedWithinThePixel) {
  for (int spp : {2, 4, 9, 16}) {
    for (int i : {0, 7, 639}) {
      for (int j : {0, 3, 479}) {
        const PixelShift shift = pixel_shift(i, j);
        const double x0 = sample_offset(i, j, 0, spp).first;
        std::vector<int> columns;
        for (int s = 0; s < spp; ++s) {
          const auto [x, y] = sample_offset(i, j, s, spp);
          EXPECT_GE(x, 0.0);
          EXPECT_LT(x, 1.0);
          EXPECT_GE(y, 0.0);
          EXPECT_LT(y, 1.0);
          EXPECT_EQ(sample_offset(shift, s, spp), std::make_pair(x, y));
          double d = x - x0;
          if (d < 0) d += 1.0;
          const double k = d * spp;
          EXPECT_NEAR(k, std::round(k), 1e-9) << spp << " " << s;
          columns.push_back(static_cast<int>(std::lround(k)) % spp);
        }
        std::sort(columns.begin(), columns.end());
        for (int s = 0; s < spp; ++s) EXPECT_EQ(columns[s], s) << spp;
      }
    }
  }
  EXPECT_EQ(sample_offset(5, 5, 0, 1), std::make_pair(0.5, 0.5));
}

TEST(Camera, FollowsTheDocumentedConvention) {
  Camera c;
  c.position = {{0, 0, 0}};
  c.look_at = {{0, 0, -1}};
  c.fov = 90;
  // Pixel (0, 0) at offset (0, 0) is the top-left corner: x = -W/H, y = 1 (tan 45 = 1).
  const Ray corner = c.generate(0, 0, 200, 100);
  const Vec3 expected = normalize(Vec3{{-2, 1, -1}});
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(corner.direction[k], expected[k], 1e-12);
  c.type = Camera::Type::Orthographic;
  c.height = 4;
  const Ray o = c.generate(200, 100, 200, 100);  // bottom-right corner
  EXPECT_NEAR(o.origin[0], 4, 1e-12);
  EXPECT_NEAR(o.origin[1], -2, 1e-12);
  EXPECT_NEAR(o.direction[2], -1, 1e-12);
}

}  // namespace
}  // namespace deflect

namespace deflect {
namespace {

// max_pieces_per_ray holds for a whole ray, not for each of its curved parts:
// a ray through two separate fields spends one budget on both.
TEST(PieceBudget, IsSharedByEveryCurvedPartOfARay) {
  const std::string scene = R"({"tolerance": 1e-4,
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 30}],
    "deflectors": [{"center": [0, 0, 0], "gravity": [0, 0.3, 0], "radius": 1},
                   {"center": [4, 0, 0], "gravity": [0, -0.3, 0], "radius": 1}]})";
  const Ray ray{{{-3, 0.2, 0}}, {{1, 0, 0}}};
  const Tolerance tolerance{1e-4, 0.0};
  // Each part's own need, counted here with the core's flattener alone.
  const LoadedScene counted = load(scene);
  CurvedRayScratch curved_scratch;
  const CurvedRay curved(counted.scene.field, ray, {0.0, 40.0}, curved_scratch);
  std::vector<std::size_t> need;
  for (const RayPart& part : curved.parts()) {
    if (!part.curved) continue;
    std::vector<PolylineVertex> poly;
    need.push_back(curved.flatten(part, tolerance, 1u << 20, poly).pieces);
  }
  ASSERT_EQ(need.size(), 2u);
  ASSERT_GT(std::min(need[0], need[1]), 2u);
  const auto truncated_with = [&](std::size_t budget) {
    const LoadedScene s = load(scene, {"max_pieces_per_ray=" + std::to_string(budget)});
    const Tracer tracer(s.scene);
    TraceScratch scratch;
    const auto hit = tracer.first_hit(ray, {0.0, 40.0}, tolerance, scratch);
    EXPECT_TRUE(hit.has_value()) << "the ray still reaches the sphere";
    return tracer.truncated_rays();
  };
  EXPECT_EQ(truncated_with(need[0] + need[1] + 4), 0u);
  // Enough for either part alone, not for both.
  EXPECT_EQ(truncated_with(std::max(need[0], need[1]) + 1), 1u);
}

}  // namespace
}  // namespace deflect

namespace deflect {
namespace {

// The checker's cube holding p is odd when floor(px/s) + floor(py/s) +
// floor(pz/s) is (scene-format.md), a point on a cube's face in the cube
// above it, as floor says: the floor at y = 0 and the box faces at y = 1 and
// y = -1, each on a boundary, against that sum at their exact hit points.
TEST(Render, CheckerCellsAreTheFormulasOnCellFacesToo) {
  for (const double y : {0.0, 1.0, -1.0}) {
    SCOPED_TRACE(y);
    const bool below = y < 0;  // the bottom face, seen from below
    const std::string scene = fmt::format(R"({{
      "camera": {{"position": [0.3, {}, 0.2], "look_at": [0, {}, 0], "up": [0, 0, -1], "fov": 60}},
      "film": {{"width": 48, "height": 48}},
      "lights": [],
      "objects": [{{"type": "plane", "point": [0, {}, 0], "normal": [0, {}, 0],
                   "material": {{"color": [1, 1, 1], "ambient": 1, "diffuse": 0,
                                "checker": {{"scale": 0.5, "color": [0, 0, 0]}}}}}}]
    }})", below ? y - 3 : y + 3, y, y, below ? -1 : 1);
    const LoadedScene loaded = load(scene);
    const Image image = render(loaded.scene, {});
    int checked = 0;
    for (int j = 0; j < 48; ++j)
      for (int i = 0; i < 48; ++i) {
        const Ray ray = loaded.scene.camera.generate(i + 0.5, j + 0.5, 48, 48);
        const double t = (y - ray.origin[1]) / ray.direction[1];
        Vec3 p = ray.at(t);
        p[1] = y;
        const double fx = p[0] / 0.5 - std::floor(p[0] / 0.5), fz = p[2] / 0.5 - std::floor(p[2] / 0.5);
        if (std::min({fx, 1 - fx, fz, 1 - fz}) < 1e-6) continue;  // on an edge between cells
        const long sum = static_cast<long>(std::floor(p[0] / 0.5)) + static_cast<long>(std::floor(y / 0.5)) +
                         static_cast<long>(std::floor(p[2] / 0.5));
        const float expected = (sum & 1) ? 0.0f : 1.0f;
        EXPECT_EQ(image.pixel(i, j)[0], expected) << i << ", " << j;
        ++checked;
      }
    EXPECT_GT(checked, 2000);
  }
}

}  // namespace
}  // namespace deflect

#include "geometry/sphere.h"

namespace deflect {
namespace {

// A scene built in code renders as the same scene loaded from its file: the
// renderer takes what it needs from the shapes themselves (an object whose
// box was left for the caller to fill vanished wherever a deflector bent the rays).
TEST(Render, ScenesBuiltInCodeRenderAsTheirFiles) {
  const LoadedScene loaded = load(R"({
    "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40},
    "film": {"width": 48, "height": 36},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}],
    "lights": [{"type": "directional", "direction": [-0.3, -0.5, -1], "intensity": [1, 1, 1]}],
    "deflectors": [{"center": [1.1, 0, 0], "gravity": [-0.4, 0, 0], "radius": 0.8}]})");
  Scene scene;
  scene.camera.position = {{0, 0, 5}};
  scene.camera.fov = 40;
  scene.film = {48, 36, 1};
  SceneObject sphere;
  sphere.shape = std::make_unique<Sphere>(Vec3{{0, 0, 0}}, 1.0);
  scene.objects.push_back(std::move(sphere));
  scene.lights.push_back({Light::Type::Directional, {}, {{-0.3, -0.5, -1}}, {{1, 1, 1}}});
  scene.field = DeflectorField({Deflector{{{1.1, 0, 0}}, {{-0.4, 0, 0}}, 0.8}});
  const Image from_file = render(loaded.scene, {}), from_code = render(scene, {});
  EXPECT_EQ(from_code.rgba, from_file.rgba);
  // And the field did bend rays onto the sphere that a straight view misses.
  Scene straight = std::move(scene);
  straight.field = DeflectorField();
  const Image unbent = render(straight, {});
  int more = 0;
  for (std::size_t p = 0; p < unbent.pixel_count(); ++p) more += from_code.rgba[4 * p + 3] > unbent.rgba[4 * p + 3];
  EXPECT_GT(more, 10);
}

// A scene built or changed in code is not checked by the loader: the renderer
// refuses what it cannot take in words (a film of -1 threw std::length_error).
TEST(Render, ScenesOutsideItsLimitsAreRefusedInWords) {
  const auto error_of = [](auto change) {
    Scene scene;
    scene.film = {8, 6, 1};
    change(scene);
    try {
      (void)render(scene, {});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("rendered");
  };
  EXPECT_EQ(error_of([](Scene&) {}), "rendered");
  EXPECT_EQ(error_of([](Scene& s) { s.film.width = -1; }),
            "render: the film is -1x6 pixels; each side must lie in 1..65536, and the film hold at most 2^28 pixels");
  EXPECT_NE(error_of([](Scene& s) { s.film.height = 0; }).find("the film is 8x0 pixels"), std::string::npos);
  EXPECT_NE(error_of([](Scene& s) { s.film = {65536, 65536, 1}; }).find("at most 2^28 pixels"), std::string::npos);
  EXPECT_EQ(error_of([](Scene& s) { s.film.spp = 0; }), "render: film.spp is 0; it must lie in 1..65536");
  EXPECT_EQ(error_of([](Scene& s) { s.tolerance = 0.0; }), "render: tolerance is 0; it must be a number > 0");
  EXPECT_NE(error_of([](Scene& s) { s.tolerance = std::nan(""); }).find("must be a number > 0"), std::string::npos);
  EXPECT_NE(error_of([](Scene& s) { s.max_pieces_per_ray = 0; }).find("at least 1"), std::string::npos);
  EXPECT_EQ(error_of([](Scene& s) { s.camera.fov = 0; }), "render: camera.fov is 0; it must lie between 0 and 180 degrees");
  EXPECT_NE(error_of([](Scene& s) {
              s.camera.type = Camera::Type::Orthographic;
              s.camera.height = std::nan("");
            }).find("camera.height is nan"),
            std::string::npos);
}

}  // namespace
}  // namespace deflect

#include <csignal>

#include "render/interrupt.h"

namespace deflect {
namespace {

// A program using the library: once a signal is recorded every render stops,
// until clear_interrupt() forgets it.
TEST(Render, ARecordedSignalStopsRendersUntilCleared) {
  install_interrupt_handlers();
  Scene scene;
  scene.film = {8, 8, 1};
  std::raise(SIGTERM);
  EXPECT_EQ(interrupt_signal(), SIGTERM);
  EXPECT_THROW(render(scene), Interrupted);
  EXPECT_THROW(render(scene), Interrupted) << "still recorded";
  clear_interrupt();
  EXPECT_FALSE(interrupted());
  EXPECT_NO_THROW(render(scene));
  for (const int s : {SIGHUP, SIGINT, SIGTERM}) std::signal(s, SIG_DFL);  // the test process as it was
}

}  // namespace
}  // namespace deflect
