// Flattening, per sight ray: build the CurvedRay (BVH walk along the ray, split
// into straight and curved parts) and flatten every curved part into a polyline
// within the renderer's tolerance. The rays are the pixel-centre rays of the
// box-bump camera at 320x240, kept only where they cross a field, through
//   - the box-bump deflector alone (examples/box_bump.json), and
//   - 10 or 10,000 deflectors scattered over the slab above the box at the same
//     density (bench_util.h: box_bump_scatter), without the bump.
// The tolerance and piece budget are the scene's, as in the renderer.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <limits>
#include <map>
#include <memory>
#include <vector>

#include "bench_util.h"
#include "core/curved_ray.h"

namespace deflect::bench {
namespace {

constexpr Interval kWholeRay{0.0, std::numeric_limits<double>::infinity()};

struct FlattenCase {
  DeflectorField field;
  Tolerance tolerance;
  std::size_t max_pieces = 0;
  std::vector<Ray> rays;  // only rays with at least one curved part
  double pieces_per_ray = 0, bounds_per_ray = 0, parts_per_ray = 0, crossings_per_ray = 0;
  std::size_t truncated = 0, pixels = 0;
};

// The pieces, curved parts and field crossings of one ray.
struct RayCount {
  std::size_t pieces = 0, bounds = 0, curved_parts = 0, crossings = 0;
  bool truncated = false;
};

RayCount flatten_ray(const FlattenCase& c, const Ray& ray, CurvedRayScratch& scratch,
                     std::vector<PolylineVertex>& poly) {
  RayCount n;
  const CurvedRay curved(c.field, ray, kWholeRay, scratch);
  n.crossings = scratch.crossings.size();
  for (const RayPart& part : curved.parts()) {
    if (!part.curved) continue;
    poly.clear();
    const FlattenStats stats = curved.flatten(part, c.tolerance, c.max_pieces, poly);
    n.pieces += stats.pieces;
    n.bounds += stats.bounds;
    n.truncated = n.truncated || stats.truncated;
    ++n.curved_parts;
  }
  return n;
}

// n = 0: the box-bump deflector; else n scattered deflectors. Built once.
const FlattenCase& flatten_case(std::size_t n) {
  static std::map<std::size_t, std::unique_ptr<FlattenCase>> cache;
  auto& slot = cache[n];
  if (slot) return *slot;
  slot = std::make_unique<FlattenCase>();
  FlattenCase& c = *slot;
  const Scene scene = load_box_bump().scene;
  c.field = n == 0 ? scene.field : DeflectorField(scatter_deflectors(n, box_bump_scatter(), 0xb0cb0b + n));
  c.tolerance = scene.flattening_tolerance();
  c.max_pieces = scene.max_pieces_per_ray;
  const int w = scene.film.width, h = scene.film.height;
  c.pixels = static_cast<std::size_t>(w) * h;
  CurvedRayScratch scratch;
  std::vector<PolylineVertex> poly;
  RayCount sum;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const Ray ray = scene.camera.generate(i + 0.5, j + 0.5, w, h);
      const RayCount k = flatten_ray(c, ray, scratch, poly);
      if (k.curved_parts == 0) continue;
      c.rays.push_back(ray);
      sum.pieces += k.pieces;
      sum.bounds += k.bounds;
      sum.curved_parts += k.curved_parts;
      sum.crossings += k.crossings;
      c.truncated += k.truncated ? 1 : 0;
    }
  const double rays = static_cast<double>(std::max<std::size_t>(1, c.rays.size()));
  c.pieces_per_ray = static_cast<double>(sum.pieces) / rays;
  c.bounds_per_ray = static_cast<double>(sum.bounds) / rays;
  c.parts_per_ray = static_cast<double>(sum.curved_parts) / rays;
  c.crossings_per_ray = static_cast<double>(sum.crossings) / rays;
  return c;
}

void run_flatten(benchmark::State& state, std::size_t n) {
  const FlattenCase& c = flatten_case(n);
  if (c.rays.empty()) {
    state.SkipWithError("no ray crosses the field");
    return;
  }
  CurvedRayScratch scratch;
  std::vector<PolylineVertex> poly;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(flatten_ray(c, c.rays[i], scratch, poly));
    if (++i == c.rays.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["rays"] = static_cast<double>(c.rays.size());
  state.counters["pieces/ray"] = c.pieces_per_ray;
  state.counters["bounds/ray"] = c.bounds_per_ray;
  state.counters["curved/ray"] = c.parts_per_ray;
  state.counters["fields/ray"] = c.crossings_per_ray;
  state.counters["truncated"] = static_cast<double>(c.truncated);
}

void BM_FlattenRayBoxBump(benchmark::State& state) { run_flatten(state, 0); }
void BM_FlattenRayField(benchmark::State& state) { run_flatten(state, static_cast<std::size_t>(state.range(0))); }

BENCHMARK(BM_FlattenRayBoxBump);
BENCHMARK(BM_FlattenRayField)->ArgName("deflectors")->Arg(10)->Arg(10000);

}  // namespace
}  // namespace deflect::bench
