// The 2-D warp in memory (no file I/O), for docs/performance.md: a 4096x4096
// 8-bit RGBA picture through the 16 deflectors of examples/warp/bench16.json
// (they cover 30% of it), the figure to set beside cv2.remap with its map
// already built (bench/warp_opencv.py stages).
//   - WarpFreshOutput/threads:{0,1}: allocates the output each time, as
//     cv2.remap does; on all cores and on one;
//   - Warp/<filter>: into an output buffer kept between runs;
//   - Copy: the memcpy of the whole picture, the floor for any warp that
//     writes a full new image.
// Real time, all cores (TBB's default); run with --benchmark_filter=Warp.
#include <benchmark/benchmark.h>

#include <tbb/global_control.h>

#include <cstdint>
#include <cstring>
#include <optional>

#include "bench_util.h"
#include "warp/warp_deflectors.h"
#include "warp/warp_engine.h"

namespace deflect::bench {
namespace {

using namespace deflect::warp;

constexpr int kSide = 4096;

const PixelBuffer& picture() {
  static const PixelBuffer image = [] {
    PixelBuffer p({kSide, kSide, 4, SampleType::U8});
    Rng rng(42);
    for (int y = 0; y < kSide; ++y) {
      auto* row = reinterpret_cast<std::uint8_t*>(p.row(y));
      for (int x = 0; x < kSide * 4; ++x)
        row[x] = static_cast<std::uint8_t>(((x / 4) ^ y) + (rng.next() & 15));
    }
    return p;
  }();
  return image;
}

const DeflectorField2& field() {
  static const DeflectorField2 f =
      scaled_field(load_warp_scene(std::string(DEFLECT_SOURCE_DIR) + "/examples/warp/bench16.json"), 1.0);
  return f;
}

void report(benchmark::State& state) {
  state.SetItemsProcessed(state.iterations() * kSide * kSide);
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(picture().layout().total_bytes()));
}

void BM_Warp(benchmark::State& state) {
  const PixelBuffer& in = picture();
  PixelBuffer out(in.layout());
  WarpOptions options;
  options.filter = static_cast<Filter>(state.range(0));
  state.SetLabel(filter_name(options.filter));
  for (auto _ : state) {
    warp_image(in, out, field(), options);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  report(state);
}

// Arg: worker threads (0: TBB's default, all cores). One thread gives the
// per-core cost, which other jobs on a shared machine disturb least.
void BM_WarpFreshOutput(benchmark::State& state) {
  const PixelBuffer& in = picture();
  std::optional<tbb::global_control> threads;
  if (state.range(0) > 0)
    threads.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    PixelBuffer out(in.layout());
    warp_image(in, out, field(), {});
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  report(state);
}

void BM_WarpCopy(benchmark::State& state) {
  const PixelBuffer& in = picture();
  PixelBuffer out(in.layout());
  for (auto _ : state) {
    std::memcpy(out.data(), in.data(), in.layout().total_bytes());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  report(state);
}

BENCHMARK(BM_WarpFreshOutput)->ArgName("threads")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Warp)
    ->Arg(static_cast<int>(Filter::Bilinear))
    ->Arg(static_cast<int>(Filter::Bicubic))
    ->Arg(static_cast<int>(Filter::Supersample))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_WarpCopy)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace deflect::bench
