// Volumes: examples/mri_head.json (the Colin27 MRI head, 181x217x181, shaded
// dvr, half-voxel steps) at 512x512, one sample per pixel, on all cores:
//   - undeflected (deflectors=[]) and deflected (its four deflectors), side by side;
//   - the alternative after a change of deflectors: resample V o T over the
//     whole grid (pull_back), rebuild the volume's bricks, render straight.
// Loading the NIfTI file is not timed. Without mricron-data the benchmarks skip.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "bench_util.h"
#include "render/renderer.h"
#include "volume/pull_back.h"

namespace deflect::bench {
namespace {

constexpr const char* kHead = "/usr/share/mricron/templates/ch2.nii.gz";

const Scene* head_scene(bool deflected) {
  static std::unique_ptr<Scene> scenes[2];
  auto& slot = scenes[deflected];
  if (!slot && std::filesystem::exists(kHead)) {
    LoadOptions options;
    options.overrides = {"film/width=512", "film/height=512", "film/spp=1"};
    if (!deflected) options.overrides.push_back("deflectors=[]");
    slot = std::make_unique<Scene>(load_scene(example_path("mri_head.json"), options).scene);
  }
  return slot.get();
}

void frame(benchmark::State& state, bool deflected) {
  const Scene* scene = head_scene(deflected);
  if (!scene) return state.SkipWithError("mricron-data is not installed (scripts/install-deps)");
  RenderOptions options;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    Image image = render(*scene, options);
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.counters["deflectors"] = static_cast<double>(scene->field.size());
}

void BM_VolumeHeadUndeflected(benchmark::State& state) { frame(state, false); }
void BM_VolumeHeadDeflected(benchmark::State& state) { frame(state, true); }

// What a volume deformer must do when the deflectors change: a new V o T
// grid, its bricks, then a straight frame of it.
void BM_VolumeHeadResampleThenRender(benchmark::State& state) {
  const Scene* deflected = head_scene(true);
  if (!deflected) return state.SkipWithError("mricron-data is not installed (scripts/install-deps)");
  RenderOptions options;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    Scene straight;
    straight.camera = deflected->camera;
    straight.film = deflected->film;
    straight.lights = deflected->lights;
    straight.background = deflected->background;
    const SceneVolume& v = deflected->volumes.front();
    straight.volumes.emplace_back(std::make_shared<const VolumeGrid>(pull_back(v.grid(), deflected->field)),
                                  v.settings());
    Image image = render(straight, options);
    benchmark::DoNotOptimize(image.rgba.data());
  }
}

double fastest(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

// threads:0 is every core the machine offers (two on the reference machine).
// Three repetitions, reported with their minimum: on a shared machine the
// fastest run is the one least disturbed by other work. CPU time is the
// process's, all threads: the figure to compare when other jobs hold cores.
#define DEFLECT_VOLUME_BENCH(fn)                                                                       \
  BENCHMARK(fn)->ArgName("threads")->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5) \
      ->MeasureProcessCPUTime()->Repetitions(3)->ComputeStatistics("min", fastest)

DEFLECT_VOLUME_BENCH(BM_VolumeHeadUndeflected);
DEFLECT_VOLUME_BENCH(BM_VolumeHeadDeflected);
DEFLECT_VOLUME_BENCH(BM_VolumeHeadResampleThenRender);

}  // namespace
}  // namespace deflect::bench
