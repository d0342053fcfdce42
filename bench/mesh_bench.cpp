// Meshes (docs/performance.md, "Meshes"):
//   (a) straight rays on the ~110,000-triangle mesh of examples/large_mesh.json,
//       1024x1024 pixel-centre camera rays, one thread: our Tracer::first_hit and
//       MeshShape::intersect against plain rtcIntersect1 on the same rays and the
//       same Embree scene, in the same run;
//   (b) the large_mesh frame (640x480, 1 spp) with its deflectors (about a third
//       of the image) against the same frame with deflectors=[];
//   (c) time to a first image, from the scene file: deflecting (load, render) against
//       baking (load, bake at the renderer's tolerance, build the baked BVH, render
//       with straight rays), for examples/teapot.json and examples/large_mesh.json.
//       BakeViaFile adds what `deflect bake` + `deflect render` add: writing the
//       baked mesh as PLY and reading it back.
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <unistd.h>

#include "bench_util.h"
#include "core/curved_ray.h"
#include "mesh/bake_scene.h"
#include "mesh/mesh_import.h"
#include "mesh/mesh_shape.h"
#include "mesh/mesh_writer.h"
#include "render/renderer.h"
#include "render/tracer.h"

namespace deflect::bench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

LoadedScene load_example(const char* name, std::vector<std::string> overrides) {
  LoadOptions options;
  options.overrides = {"film/spp=1"};
  for (auto& o : overrides) options.overrides.push_back(std::move(o));
  return load_scene(example_path(name), options);
}

// --- (a) straight rays -------------------------------------------------------

struct StraightCase {
  std::unique_ptr<Scene> scene;
  std::vector<Ray> rays;
};

const StraightCase& straight_case() {
  static const StraightCase c = [] {
    StraightCase s;
    s.scene = std::make_unique<Scene>(load_example("large_mesh.json", {"deflectors=[]"}).scene);
    const int n = 1024;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) s.rays.push_back(s.scene->camera.generate(i + 0.5, j + 0.5, n, n));
    return s;
  }();
  return c;
}

const MeshShape& large_mesh_shape() { return dynamic_cast<const MeshShape&>(*straight_case().scene->objects[0].shape); }

void BM_MeshStraightTracerFirstHit(benchmark::State& state) {
  const StraightCase& c = straight_case();
  const Tracer tracer(*c.scene);
  const Tolerance tol = c.scene->flattening_tolerance();
  TraceScratch scratch;
  std::size_t hits = 0;
  for (auto _ : state)
    for (const Ray& ray : c.rays) hits += tracer.first_hit(ray, {0.0, kInf}, tol, scratch).has_value();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * c.rays.size()));
  state.counters["hit_fraction"] = static_cast<double>(hits) / static_cast<double>(state.iterations() * c.rays.size());
  state.counters["triangles"] = static_cast<double>(large_mesh_shape().mesh().triangle_count());
}

void BM_MeshStraightShapeIntersect(benchmark::State& state) {
  const StraightCase& c = straight_case();
  const Shape& shape = large_mesh_shape();
  std::size_t hits = 0;
  for (auto _ : state)
    for (const Ray& ray : c.rays) hits += shape.intersect(ray, {0.0, kInf}).has_value();
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * c.rays.size()));
}

// What a user of Embree alone would write: float ray, fresh context, rtcIntersect1.
void BM_MeshStraightRawEmbree(benchmark::State& state) {
  const StraightCase& c = straight_case();
  const RTCScene scene = large_mesh_shape().embree_scene();
  // The scene's vertices are measured from the mesh's centre: the same rays,
  // measured from there too, before timing (a plain Embree user's scene would
  // be in world coordinates, so the shift is ours, not theirs).
  std::vector<Ray> rays = c.rays;
  const MeshShape::BvhFrame& frame = large_mesh_shape().embree_frame();
  for (Ray& ray : rays) ray = {(ray.origin - frame.origin) * frame.scale, ray.direction * frame.scale};
  std::size_t hits = 0;
  for (auto _ : state)
    for (const Ray& ray : rays) {
      RTCRayHit rh;
      rh.ray.org_x = static_cast<float>(ray.origin[0]);
      rh.ray.org_y = static_cast<float>(ray.origin[1]);
      rh.ray.org_z = static_cast<float>(ray.origin[2]);
      rh.ray.dir_x = static_cast<float>(ray.direction[0]);
      rh.ray.dir_y = static_cast<float>(ray.direction[1]);
      rh.ray.dir_z = static_cast<float>(ray.direction[2]);
      rh.ray.tnear = 0.0f;
      rh.ray.tfar = std::numeric_limits<float>::infinity();
      rh.ray.time = 0.0f;
      rh.ray.mask = ~0u;
      rh.ray.id = 0;
      rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      rtcIntersect1(scene, &context, &rh);
      hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * c.rays.size()));
}

// --- (b) whole frames ----------------------------------------------------------

const Scene& frame_scene(bool deflected) {
  static std::map<bool, std::unique_ptr<Scene>> cache;
  auto& slot = cache[deflected];
  if (!slot)
    slot = std::make_unique<Scene>(
        load_example("large_mesh.json", deflected ? std::vector<std::string>{} : std::vector<std::string>{"deflectors=[]"})
            .scene);
  return *slot;
}

// The fraction of pixel-centre rays with a curved part: the image the fields cover.
double covered_fraction(const Scene& s) {
  CurvedRayScratch scratch;
  std::size_t covered = 0;
  for (int j = 0; j < s.film.height; ++j)
    for (int i = 0; i < s.film.width; ++i) {
      const CurvedRay ray(s.field, s.camera.generate(i + 0.5, j + 0.5, s.film.width, s.film.height), {0.0, kInf},
                          scratch);
      bool curved = false;
      for (const RayPart& p : ray.parts()) curved = curved || p.curved;
      covered += curved;
    }
  return static_cast<double>(covered) / (static_cast<double>(s.film.width) * s.film.height);
}

void run_frame(benchmark::State& state, bool deflected) {
  const Scene& scene = frame_scene(deflected);
  RenderOptions options;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    Image image = render(scene, options);
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.counters["covered"] = covered_fraction(scene);
}
void BM_MeshFrameStraight(benchmark::State& state) { run_frame(state, false); }
void BM_MeshFrameDeflected(benchmark::State& state) { run_frame(state, true); }

// --- (c) time to a first image ---------------------------------------------------

enum class Route { Deflect, Bake, BakeViaFile };

// The scene with each mesh replaced by its baked version and no deflectors.
Scene baked_scene(Scene scene, std::vector<NamedMesh> baked, bool via_file) {
  std::size_t next = 0;
  for (SceneObject& o : scene.objects) {
    if (!dynamic_cast<const MeshShape*>(o.shape.get())) continue;
    TriangleMesh mesh = std::move(baked[next++].mesh);
    if (via_file) {
      const std::filesystem::path file =
          std::filesystem::temp_directory_path() / ("deflect_bench_" + std::to_string(::getpid()) + ".ply");
      write_meshes_atomically({{"baked", std::move(mesh)}}, file, {"bench"});
      mesh = import_mesh(file);
      std::filesystem::remove(file);
    }
    o.shape = std::make_unique<MeshShape>(std::move(mesh));
  }
  scene.field = DeflectorField{};
  return scene;
}

void run_first_image(benchmark::State& state, const char* example, Route route) {
  RenderOptions options;
  options.threads = static_cast<int>(state.range(0));
  std::size_t triangles = 0;
  for (auto _ : state) {
    LoadedScene loaded = load_example(example, {});
    Image image;
    if (route == Route::Deflect) {
      image = render(loaded.scene, options);
    } else {
      SceneBakeStats stats;
      std::vector<NamedMesh> meshes = bake_scene(loaded.scene, 4'000'000, &stats);
      triangles = stats.output_triangles;
      const Scene straight = baked_scene(std::move(loaded.scene), std::move(meshes), route == Route::BakeViaFile);
      image = render(straight, options);
    }
    benchmark::DoNotOptimize(image.rgba.data());
  }
  if (route != Route::Deflect) state.counters["baked_triangles"] = static_cast<double>(triangles);
}

void BM_MeshFirstImageTeapotDeflect(benchmark::State& s) { run_first_image(s, "teapot.json", Route::Deflect); }
void BM_MeshFirstImageTeapotBake(benchmark::State& s) { run_first_image(s, "teapot.json", Route::Bake); }
void BM_MeshFirstImageTeapotBakeViaFile(benchmark::State& s) { run_first_image(s, "teapot.json", Route::BakeViaFile); }
void BM_MeshFirstImageLargeDeflect(benchmark::State& s) { run_first_image(s, "large_mesh.json", Route::Deflect); }
void BM_MeshFirstImageLargeBake(benchmark::State& s) { run_first_image(s, "large_mesh.json", Route::Bake); }
void BM_MeshFirstImageLargeBakeViaFile(benchmark::State& s) { run_first_image(s, "large_mesh.json", Route::BakeViaFile); }

// The parts of (c), apart: loading alone and baking alone.
void BM_MeshLoadLarge(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(load_example("large_mesh.json", {}).scene.objects.size());
}
void BM_MeshBakeOnly(benchmark::State& state, const char* example) {
  const LoadedScene loaded = load_example(example, {});
  for (auto _ : state) benchmark::DoNotOptimize(bake_scene(loaded.scene, 4'000'000).size());
}
void BM_MeshBakeOnlyTeapot(benchmark::State& s) { BM_MeshBakeOnly(s, "teapot.json"); }
void BM_MeshBakeOnlyLarge(benchmark::State& s) { BM_MeshBakeOnly(s, "large_mesh.json"); }

BENCHMARK(BM_MeshStraightRawEmbree)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MeshStraightShapeIntersect)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MeshStraightTracerFirstHit)->Unit(benchmark::kMillisecond)->UseRealTime();

// threads:1 is one worker; threads:0 is every core the machine offers.
#define DEFLECT_MESH_BENCH(fn) \
  BENCHMARK(fn)->ArgName("threads")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime()
DEFLECT_MESH_BENCH(BM_MeshFrameStraight);
DEFLECT_MESH_BENCH(BM_MeshFrameDeflected);
DEFLECT_MESH_BENCH(BM_MeshFirstImageTeapotDeflect);
DEFLECT_MESH_BENCH(BM_MeshFirstImageTeapotBake);
DEFLECT_MESH_BENCH(BM_MeshFirstImageTeapotBakeViaFile);
DEFLECT_MESH_BENCH(BM_MeshFirstImageLargeDeflect);
DEFLECT_MESH_BENCH(BM_MeshFirstImageLargeBake);
DEFLECT_MESH_BENCH(BM_MeshFirstImageLargeBakeViaFile);
BENCHMARK(BM_MeshLoadLarge)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MeshBakeOnlyTeapot)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MeshBakeOnlyLarge)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace deflect::bench
