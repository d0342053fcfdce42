// Whole frames: examples/box_bump.json at 320x240, one sample per pixel, rendered
//   - undeflected (deflectors=[]), as a straight-ray baseline,
//   - deflected, as the example stands (one deflector: the bump),
//   - with 10 or 10,000 more deflectors scattered over the slab above the box
//     (bench_util.h: box_bump_scatter; |G|/R = 0.3), passed to the loader as a
//     "deflectors=[...]" override exactly as `deflect render --set` would.
// Each is timed on one thread (stable figures) and on all cores. Loading the
// scene (parsing 10,000 deflectors, building the BVH) is not timed.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_util.h"
#include "render/renderer.h"

namespace deflect::bench {
namespace {

enum class Frame { Undeflected, Deflected, Plus10, Plus10000 };

std::vector<std::string> frame_overrides(Frame f) {
  switch (f) {
    case Frame::Undeflected: return {"deflectors=[]"};
    case Frame::Deflected: return {};
    case Frame::Plus10: return {deflectors_override(box_bump_with_extra(10))};
    case Frame::Plus10000: return {deflectors_override(box_bump_with_extra(10000))};
  }
  return {};
}

const Scene& frame_scene(Frame f) {
  static std::map<Frame, std::unique_ptr<Scene>> cache;
  auto& slot = cache[f];
  if (!slot) slot = std::make_unique<Scene>(load_box_bump(frame_overrides(f)).scene);
  return *slot;
}

void run_frame(benchmark::State& state, Frame f) {
  const Scene& scene = frame_scene(f);
  RenderOptions options;
  options.threads = static_cast<int>(state.range(0));  // 0: all cores
  RenderStats stats;
  for (auto _ : state) {
    Image image = render(scene, options, &stats);
    benchmark::DoNotOptimize(image.rgba.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * scene.film.width * scene.film.height);
  state.counters["deflectors"] = static_cast<double>(scene.field.size());
  state.counters["truncated"] = static_cast<double>(stats.truncated_rays);
}

void BM_FrameUndeflected(benchmark::State& state) { run_frame(state, Frame::Undeflected); }
void BM_FrameDeflected(benchmark::State& state) { run_frame(state, Frame::Deflected); }
void BM_FramePlus10(benchmark::State& state) { run_frame(state, Frame::Plus10); }
void BM_FramePlus10000(benchmark::State& state) { run_frame(state, Frame::Plus10000); }

// threads:1 is one worker; threads:0 is every core the machine offers.
#define DEFLECT_FRAME_BENCH(fn) \
  BENCHMARK(fn)->ArgName("threads")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime()

DEFLECT_FRAME_BENCH(BM_FrameUndeflected);
DEFLECT_FRAME_BENCH(BM_FrameDeflected);
DEFLECT_FRAME_BENCH(BM_FramePlus10);
DEFLECT_FRAME_BENCH(BM_FramePlus10000);

}  // namespace
}  // namespace deflect::bench
