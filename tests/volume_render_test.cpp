// Rendering a volume V through deflectors must match rendering the pulled-back
// volume V o T with straight rays (docs/deflectors.md, "Volumes"). The pulled-
// back volume is resampled here on a finer grid with T and trilinear
// interpolation written out in the test, then rendered without deflectors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "image/image_writer.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "volume/scene_volume.h"
#include "volume/volume_integrator.h"

namespace deflect {
namespace {

constexpr int kCoarse = 48;  // the volume V
constexpr int kFine = 112;   // the pulled-back volume V o T: finer, since T compresses it locally
constexpr double kLo = -1.0, kHi = 1.0;

// Two smooth blobs, inside the box with room to spare.
double blobs(double x, double y, double z) {
  const auto g = [](double dx, double dy, double dz, double s) { return std::exp(-(dx * dx + dy * dy + dz * dz) / (s * s)); };
  return g(x - 0.15, y + 0.1, z, 0.45) + 0.8 * g(x + 0.35, y - 0.3, z + 0.2, 0.3);
}

std::vector<float> coarse_values() {
  std::vector<float> v(kCoarse * kCoarse * kCoarse);
  const double h = (kHi - kLo) / (kCoarse - 1);
  for (int k = 0; k < kCoarse; ++k)
    for (int j = 0; j < kCoarse; ++j)
      for (int i = 0; i < kCoarse; ++i) v[i + kCoarse * (j + kCoarse * k)] = static_cast<float>(blobs(kLo + i * h, kLo + j * h, kLo + k * h));
  return v;
}

// Independent trilinear interpolation of the coarse grid at a world point (0 outside).
double coarse_at(const std::vector<float>& v, double x, double y, double z) {
  const double h = (kHi - kLo) / (kCoarse - 1);
  const double p[3] = {(x - kLo) / h, (y - kLo) / h, (z - kLo) / h};
  int c[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    if (p[a] < 0 || p[a] > kCoarse - 1) return 0.0;
    c[a] = std::min(static_cast<int>(p[a]), kCoarse - 2);
    f[a] = p[a] - c[a];
  }
  double sum = 0;
  for (int corner = 0; corner < 8; ++corner) {
    double w = 1;
    int idx[3];
    for (int a = 0; a < 3; ++a) {
      const int bit = (corner >> a) & 1;
      w *= bit ? f[a] : 1 - f[a];
      idx[a] = c[a] + bit;
    }
    sum += w * v[idx[0] + kCoarse * (idx[1] + kCoarse * idx[2])];
  }
  return sum;
}

struct TestDeflector {
  Vec3 c, g;
  double r;
};
const TestDeflector kDeflectors[] = {{{{0.25, 0.0, 0.1}}, {{-0.3, 0.15, 0.05}}, 0.6},
                                     {{{-0.3, -0.2, 0.0}}, {{0.0, 0.2, 0.1}}, 0.45}};

// T_all = T_1 o T_0, the formula of docs/deflectors.md written out again.
Vec3 pull(Vec3 p) {
  for (const TestDeflector& d : kDeflectors) {
    const double w = 1.0 - length_squared(p - d.c) / (d.r * d.r);
    if (w > 0) p = p + d.g * (w * w);
  }
  return p;
}

Affine3 box_affine(int n) {
  Affine3 a;
  for (int k = 0; k < 3; ++k) a.linear(k, k) = (kHi - kLo) / (n - 1);
  a.offset = splat<3>(kLo);
  return a;
}

std::shared_ptr<const VolumeGrid> pulled_back_grid(const std::vector<float>& coarse) {
  std::vector<float> v(static_cast<std::size_t>(kFine) * kFine * kFine);
  const double h = (kHi - kLo) / (kFine - 1);
  for (int k = 0; k < kFine; ++k)
    for (int j = 0; j < kFine; ++j)
      for (int i = 0; i < kFine; ++i) {
        const Vec3 q = pull({{kLo + i * h, kLo + j * h, kLo + k * h}});
        v[i + static_cast<std::size_t>(kFine) * (j + kFine * k)] = static_cast<float>(coarse_at(coarse, q[0], q[1], q[2]));
      }
  return std::make_shared<const VolumeGrid>(GridSize{kFine, kFine, kFine}, std::move(v), box_affine(kFine));
}

// Opacity per voxel-length of `from_length` re-expressed per `to_length`: the
// same material. The power is not piecewise linear, hence many points.
std::vector<OpacityPoint> opacities(double from_length, double to_length) {
  std::vector<OpacityPoint> out;
  for (int k = 0; k <= 128; ++k) {
    const double v = 1.2 * k / 128.0;
    const double alpha = 0.15 * std::clamp((v - 0.15) / 0.6, 0.0, 1.0);
    out.push_back({v, 1.0 - std::pow(1.0 - alpha, to_length / from_length)});
  }
  return out;
}

VolumeSettings settings(VolumeMode mode, double voxel_length) {
  VolumeSettings s;
  s.mode = mode;
  const std::vector<ColorPoint> colors = {{0.1, {{0.2, 0.4, 0.9}}}, {0.6, {{0.9, 0.7, 0.3}}}, {1.0, {{1.0, 0.95, 0.9}}}};
  const double coarse_length = (kHi - kLo) / (kCoarse - 1);
  if (mode == VolumeMode::Mip) s.transfer = TransferFunction(colors, {{0.0, 0.0}, {1.0, 1.0}});
  else s.transfer = TransferFunction(colors, opacities(coarse_length, voxel_length));
  s.iso_value = 0.5;
  s.shading.enabled = mode != VolumeMode::Mip;
  return s;
}

Scene base_scene() {
  Scene scene;
  scene.camera.position = {{0.6, 0.9, 4.2}};
  scene.camera.look_at = {};
  scene.camera.fov = 34;
  scene.film = {128, 128, 1};
  scene.background = {};
  scene.lights.push_back({Light::Type::Directional, {}, {{-0.3, -0.5, -1.0}}, {{1, 1, 1}}});
  return scene;
}

Image render_deflected(VolumeMode mode, bool deflect) {
  Scene scene = base_scene();
  std::vector<Deflector> field;
  for (const TestDeflector& d : kDeflectors) field.push_back({d.c, d.g, d.r});
  if (deflect) scene.field = DeflectorField(field);
  auto grid = std::make_shared<const VolumeGrid>(GridSize{kCoarse, kCoarse, kCoarse}, coarse_values(), box_affine(kCoarse));
  scene.volumes.emplace_back(grid, settings(mode, grid->voxel_length()));
  return render(scene, {});
}

Image render_pulled_back(VolumeMode mode) {
  Scene scene = base_scene();
  auto grid = pulled_back_grid(coarse_values());
  scene.volumes.emplace_back(grid, settings(mode, grid->voxel_length()));
  return render(scene, {});
}

double psnr(const Image& a, const Image& b) {
  double se = 0;
  for (std::size_t k = 0; k < a.rgba.size(); ++k) {
    if (k % 4 == 3) continue;
    const double d = std::clamp(a.rgba[k], 0.0f, 1.0f) - std::clamp(b.rgba[k], 0.0f, 1.0f);
    se += d * d;
  }
  const double mse = se / (a.rgba.size() * 3 / 4);
  return 10.0 * std::log10(1.0 / std::max(mse, 1e-12));
}

double coverage(const Image& image) {
  double sum = 0;
  for (std::size_t k = 3; k < image.rgba.size(); k += 4) sum += image.rgba[k];
  return sum / image.pixel_count();
}

class DeflectedVolume : public ::testing::TestWithParam<VolumeMode> {};

TEST_P(DeflectedVolume, MatchesStraightRenderingOfPulledBackVolume) {
  const Image deflected = render_deflected(GetParam(), true);
  const Image reference = render_pulled_back(GetParam());
  const Image straight = render_deflected(GetParam(), false);
  EXPECT_GT(coverage(reference), 0.1) << "the test volume barely shows";
  // The deflectors must change the picture a lot, or the comparison proves nothing.
  EXPECT_LT(psnr(straight, reference), 33.0);
  EXPECT_GE(psnr(deflected, reference), 35.0);
  EXPECT_GT(psnr(deflected, reference), psnr(straight, reference) + 15.0);
  if (std::getenv("VOLUME_TEST_DUMP")) {
    std::printf("straight %.2f deflected %.2f\n", psnr(straight, reference), psnr(deflected, reference));
    const std::string m = std::to_string(static_cast<int>(GetParam()));
    write_image_atomically(deflected, "/tmp/vol/t_deflected" + m + ".png");
    write_image_atomically(reference, "/tmp/vol/t_reference" + m + ".png");
    write_image_atomically(straight, "/tmp/vol/t_straight" + m + ".png");
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, DeflectedVolume, ::testing::Values(VolumeMode::Dvr, VolumeMode::Mip, VolumeMode::Iso),
                         [](const ::testing::TestParamInfo<VolumeMode>& mode) {
                           return mode.param == VolumeMode::Dvr ? "Dvr" : mode.param == VolumeMode::Mip ? "Mip" : "Iso";
                         });

// The blobs in iso mode through the test's deflectors.
Scene deflected_iso_scene(const std::vector<float>& values) {
  Scene scene = base_scene();
  std::vector<Deflector> field;
  for (const TestDeflector& d : kDeflectors) field.push_back({d.c, d.g, d.r});
  scene.field = DeflectorField(field);
  auto grid = std::make_shared<const VolumeGrid>(GridSize{kCoarse, kCoarse, kCoarse}, values, box_affine(kCoarse));
  scene.volumes.emplace_back(grid, settings(VolumeMode::Iso, grid->voxel_length()));
  return scene;
}

// An iso hit through deflectors lies on the iso-surface: the value the test's
// own trilinear interpolation gives at T_all(L(t_first)) is the iso-value, for
// every ray that finds one, at a loose tolerance (long chords, whose samples
// may tell the side of the iso-value differently from the curve near a
// crossing) as at a tight one. With straight rays as the check on the check.
TEST(VolumeDeflection, IsoHitsLieOnTheIsoSurface) {
  const std::vector<float> values = coarse_values();
  const Scene scene = deflected_iso_scene(values);
  const CameraRays camera(scene.camera, scene.film.width, scene.film.height);
  VolumeScratch scratch;
  for (const double tolerance : {3e-2, 1e-3}) {
    int hits = 0, curved = 0;
    double worst = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        const Ray ray = camera.at(2 * x + 0.5, 2 * y + 0.5);
        const VolumeLayer layer =
            integrate_volumes(scene, ray, std::numeric_limits<double>::infinity(), {tolerance, 0}, scratch);
        if (!(layer.alpha > 0)) continue;
        ++hits;
        const Vec3 p = ray.at(layer.t_first), q = pull(p);
        if (length(q - p) > 1e-3) ++curved;
        worst = std::max(worst, std::abs(coarse_at(values, q[0], q[1], q[2]) - 0.5));
      }
    EXPECT_GT(hits, 400) << tolerance;
    EXPECT_GT(curved, 100) << tolerance;
    EXPECT_LT(worst, 1e-5) << "tolerance " << tolerance;
  }
}

// Whether a pixel shows the iso-surface is decided by the curve, not by its
// flattening chords: where the curve T_all(L(t)) rises above the iso-value
// (the test marches it in steps of 1/8 of the renderer's), the ray must find
// a crossing, and where it stays below, none, for grazing rays at the
// silhouettes too. Loose chords (3e-2, two thirds of a voxel) used to miss
// such crossings whenever their samples stayed below the value.
TEST(VolumeDeflection, IsoCoverageFollowsTheCurveNotItsChords) {
  const std::vector<float> values = coarse_values();
  const Scene scene = deflected_iso_scene(values);
  const CameraRays camera(scene.camera, scene.film.width, scene.film.height);
  const double renderer_step = 0.5 * scene.volumes.front().grid().voxel_length();
  VolumeScratch scratch;
  // 1e-3 in value: about 5e-4 of the blobs' gradient, far above the depth a
  // straight march of the renderer's step can miss at these curvatures.
  constexpr double kMargin = 1e-3;
  int shown = 0, grazing = 0, wrong = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const Ray ray = camera.at(2 * x + 0.5, 2 * y + 0.5);
      double highest = -1;
      for (double t = 2.0; t < 7.0; t += renderer_step / 8) {
        const Vec3 q = pull(ray.at(t));
        highest = std::max(highest, coarse_at(values, q[0], q[1], q[2]));
      }
      const VolumeLayer layer =
          integrate_volumes(scene, ray, std::numeric_limits<double>::infinity(), {3e-2, 0}, scratch);
      const bool found = layer.alpha > 0;
      shown += found;
      if (std::abs(highest - 0.5) < 0.02) ++grazing;
      if ((highest > 0.5 + kMargin && !found) || (highest < 0.5 - kMargin && found)) {
        ++wrong;
        ADD_FAILURE() << "pixel (" << 2 * x << ", " << 2 * y << "): the curve reaches " << highest
                      << ", the ray " << (found ? "shows" : "misses") << " the iso-surface";
      }
    }
  EXPECT_GT(shown, 400);
  EXPECT_GT(grazing, 20) << "too few rays graze the surface to test anything";
  EXPECT_EQ(wrong, 0);
}

// A constant volume is its own pull-back (V o T = V when the field lies inside
// the box), so deflecting it must change nothing. A curved ray is longer in
// volume space than the straight one it stands for: without the opacity
// correction alpha' = 1 - (1 - alpha)^(dt/dt_ref) the deflected field would
// show up darker.
TEST(VolumeDeflection, ConstantVolumeIsInvariantUnderDeflection) {
  Scene scene = base_scene();
  scene.camera.position = {{0.0, 0.0, 4.0}};
  auto grid = std::make_shared<const VolumeGrid>(GridSize{kCoarse, kCoarse, kCoarse},
                                                 std::vector<float>(kCoarse * kCoarse * kCoarse, 1.0f), box_affine(kCoarse));
  VolumeSettings s;
  s.transfer = TransferFunction({{1.0, {{1.0, 0.8, 0.6}}}}, {{1.0, 0.04}});
  s.shading.enabled = false;
  scene.volumes.emplace_back(grid, s);
  const Image straight = render(scene, {});
  scene.field = DeflectorField({{{{0.0, 0.0, 0.0}}, {{0.33, 0.0, 0.0}}, 0.6}, {{{0.1, 0.3, 0.2}}, {{0.0, -0.2, 0.1}}, 0.4}});
  const Image deflected = render(scene, {});
  EXPECT_GT(coverage(straight), 0.2);
  EXPECT_GE(psnr(deflected, straight), 55.0);  // about 48 dB without the correction
  // Fields pushing along the view, so chords stretch and squeeze the ray
  // against the volume's space most: each sample must stand for the t between
  // its neighbours (the chords' slopes alone left a sample's worth of error
  // where chords are short, 12% of the optical depth at step 0.5).
  scene.field = DeflectorField({{{{0.0, 0.0, 0.2}}, {{0.0, 0.0, 0.3}}, 0.5}, {{{0.2, 0.1, -0.2}}, {{0.0, 0.0, -0.25}}, 0.45}});
  const Image along = render(scene, {});
  double worst = 0;
  for (std::size_t k = 3; k < along.rgba.size(); k += 4) worst = std::max(worst, static_cast<double>(std::abs(along.rgba[k] - straight.rgba[k])));
  EXPECT_LT(worst, 5e-3);  // what is left: where the lattice meets the box
  EXPECT_GE(psnr(along, straight), 70.0);  // 65 dB with the chords' slopes
  if (std::getenv("VOLUME_TEST_DUMP"))
    std::printf("constant %.2f, along the view %.2f (alpha off by %.4f at most)\n", psnr(deflected, straight),
                psnr(along, straight), worst);
}

}  // namespace
}  // namespace deflect
