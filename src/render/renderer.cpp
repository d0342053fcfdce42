#include "render/renderer.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "render/interrupt.h"
#include "render/progress.h"
#include "render/shading.h"
#include "render/tile_cull.h"
#include "volume/volume_integrator.h"

namespace deflect {
namespace {

constexpr int kTile = 16;

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

double unit(std::uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; }

// The loader checks a scene read from a file; one built or changed in code
// comes here unchecked, and a film of -1 pixels threw std::length_error from
// deep inside, a tolerance of 0 flattened every ray to its piece budget.
void check_renderable(const Scene& scene) {
  const Film& f = scene.film;
  if (f.width < 1 || f.height < 1 || f.width > kMaxFilmSide || f.height > kMaxFilmSide ||
      static_cast<double>(f.width) * f.height > kMaxFilmPixels)
    throw std::invalid_argument(fmt::format(
        "render: the film is {}x{} pixels; each side must lie in 1..{}, and the film hold at most 2^28 pixels", f.width,
        f.height, kMaxFilmSide));
  if (f.spp < 1 || f.spp > kMaxSpp)
    throw std::invalid_argument(fmt::format("render: film.spp is {}; it must lie in 1..{}", f.spp, kMaxSpp));
  if (scene.tolerance && !(std::isfinite(*scene.tolerance) && *scene.tolerance > 0))
    throw std::invalid_argument(fmt::format("render: tolerance is {}; it must be a number > 0", *scene.tolerance));
  // Without one, the camera's pixel footprint gives it: a field of view or
  // height of 0 or NaN would give none.
  const Camera& c = scene.camera;
  if (!scene.tolerance && c.type == Camera::Type::Perspective && !(c.fov > 0 && c.fov < 180))
    throw std::invalid_argument(fmt::format("render: camera.fov is {}; it must lie between 0 and 180 degrees", c.fov));
  if (!scene.tolerance && c.type == Camera::Type::Orthographic && !(std::isfinite(c.height) && c.height > 0))
    throw std::invalid_argument(fmt::format("render: camera.height is {}; it must be a number > 0", c.height));
  if (scene.max_pieces_per_ray < 1) throw std::invalid_argument("render: max_pieces_per_ray is 0; it must be at least 1");
}

}  // namespace

PixelShift pixel_shift(int i, int j) {
  const std::uint64_t h = mix((static_cast<std::uint64_t>(j) << 32) ^ static_cast<std::uint64_t>(i));
  return {unit(h), unit(mix(h))};
}

std::pair<double, double> sample_offset(const PixelShift& shift, int s, int spp) {
  if (spp <= 1) return {0.5, 0.5};
  // Hammersley points ((s + 1/2) / spp, radical inverse of s) are stratified for
  // any count; the per-pixel toroidal shift decorrelates neighbours.
  std::uint32_t bits = static_cast<std::uint32_t>(s);
  bits = (bits << 16) | (bits >> 16);
  bits = ((bits & 0x55555555u) << 1) | ((bits & 0xAAAAAAAAu) >> 1);
  bits = ((bits & 0x33333333u) << 2) | ((bits & 0xCCCCCCCCu) >> 2);
  bits = ((bits & 0x0F0F0F0Fu) << 4) | ((bits & 0xF0F0F0F0u) >> 4);
  bits = ((bits & 0x00FF00FFu) << 8) | ((bits & 0xFF00FF00u) >> 8);
  const double radical = static_cast<double>(bits) * 0x1.0p-32;
  // Both sums lie in [0, 2), so wrapping is one exact subtraction (x - floor(x)
  // without the library call baseline x86-64 makes for floor).
  double x = (s + 0.5) / spp + shift.x, y = radical + shift.y;
  if (x >= 1.0) x -= 1.0;
  if (y >= 1.0) y -= 1.0;
  return {x, y};
}

std::pair<double, double> sample_offset(int i, int j, int s, int spp) {
  if (spp <= 1) return {0.5, 0.5};
  return sample_offset(pixel_shift(i, j), s, spp);
}

Image render(const Scene& scene, const RenderOptions& options, RenderStats* stats) {
  check_renderable(scene);
  const int W = scene.film.width, H = scene.film.height, spp = scene.film.spp;
  Image image{W, H, std::vector<float>(static_cast<std::size_t>(W) * H * 4, 0.0f)};
  const Tracer tracer(scene);
  const Tolerance tolerance = scene.flattening_tolerance();
  const CameraRays camera(scene.camera, W, H);
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;

  std::atomic<std::size_t> volume_truncated{0};  // volume legs of rays that ran out of pieces
  std::atomic<std::size_t> pixels_done{0};
  ProgressBar progress(static_cast<std::size_t>(tiles_x) * tiles_y, options.progress);
  const auto render_tile = [&](int tile) {
    if (interrupted()) return;  // Ctrl-C: finish quickly
    thread_local TraceScratch scratch;
    thread_local VolumeScratch volume_scratch;
    const int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
    // The tile's finished pixels, counted in however the tile ends.
    struct Count {
      std::atomic<std::size_t>& total;
      std::size_t n = 0;
      ~Count() { total.fetch_add(n, std::memory_order_relaxed); }
    } finished{pixels_done};
    // A tile whose rays all miss every field traces them as straight rays.
    const bool straight = !scene.field.empty() && film_rect_misses_fields(scene.field, scene.camera, camera, x0, y0,
                                                                          std::min(W, x0 + kTile), std::min(H, y0 + kTile));
    for (int j = y0; j < std::min(H, y0 + kTile); ++j)
      for (int i = x0; i < std::min(W, x0 + kTile); ++i) {
        // Pixel by pixel too, and sample by sample: a sample through thousands
        // of overlapping fields takes milliseconds, a pixel of 1,500 of them
        // seconds, a tile minutes. The pixels not finished stay transparent black.
        if (interrupted()) return;
        Vec3 sum{};
        double covered = 0;
        const PixelShift shift = spp > 1 ? pixel_shift(i, j) : PixelShift{};
        for (int s = 0; s < spp; ++s) {
          if (s > 0 && interrupted()) return;
          const auto [sx, sy] = sample_offset(shift, s, spp);
          const Ray ray = camera.at(i + sx, j + sy);
          const double far = std::numeric_limits<double>::infinity();
          // Sight rays start just past the eye: an eye exactly on a surface (a
          // camera in the plane y = 0) hit it at t = 0 in every direction.
          const Interval sight{1e-12 * (1.0 + length(ray.origin)), far};
          // Without objects no hit is possible: skip flattening rays for nothing.
          const auto hit = scene.objects.empty() ? std::nullopt
                           : straight            ? tracer.first_hit_straight(ray, sight)
                                                 : tracer.first_hit(ray, sight, tolerance, scratch);
          const Vec3 behind = hit ? shade(scene, tracer, *hit, ray.direction, scratch) : scene.background;
          if (scene.volumes.empty()) {
            sum += behind;
            covered += hit ? 1 : 0;
            continue;
          }
          // Volumes in front of the surface (or of the background), composited over it:
          // the surface hit ends the integration, alpha is the accumulated opacity.
          const VolumeLayer v = integrate_volumes(scene, ray, hit ? hit->t : far, tolerance, volume_scratch, straight);
          if (v.truncated) volume_truncated.fetch_add(1, std::memory_order_relaxed);
          sum += v.color + behind * (1.0 - v.alpha);
          covered += hit ? 1.0 : v.alpha;
        }
        // A stop request cuts the flattening of the samples in flight short
        // (core/stop_request.h): their pixel is not finished.
        if (interrupted()) return;
        float* px = &image.rgba[(static_cast<std::size_t>(j) * W + i) * 4];
        for (int c = 0; c < 3; ++c) px[c] = static_cast<float>(sum[c] / spp);
        px[3] = static_cast<float>(covered) / static_cast<float>(spp);
        ++finished.n;
      }
    progress.advance();
  };

  // More threads than cores only compete for them (and TBB warns that it
  // ignores the request); its arena crashed when asked for some 70,000.
  const int cores = tbb::this_task_arena::max_concurrency();
  const int threads = options.threads > 0 ? std::min(options.threads, cores) : cores;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const tbb::blocked_range<int>& r) {
      for (int t = r.begin(); t != r.end(); ++t) render_tile(t);
    });
  });
  const bool stopped = interrupted();
  if (stopped && !options.keep_partial) throw Interrupted(interrupt_signal());
  if (stats) {
    stats->truncated_rays = tracer.truncated_rays() + volume_truncated.load();
    stats->tiles_done = progress.done();
    stats->pixels_done = pixels_done.load();
    stats->tiles_total = static_cast<std::size_t>(tiles_x) * tiles_y;
    stats->interrupted_by = stopped ? interrupt_signal() : 0;
  }
  return image;
}

}  // namespace deflect
