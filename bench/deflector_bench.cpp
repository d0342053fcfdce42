// One deflector, one point: T(p), its Jacobian DT(p) and T^-1(q), in 3-D and 2-D.
// The deflector is the box-bump one, <C, G, R> = <(1.3, 0.1, 0.1), (-0.5, 0, 0), 0.8>
// (|G|/R = 0.625, near the foldover bound, so the inverse's Newton solve works
// hard); the 2-D one drops the last coordinate. Points are uniform in the ball:
// outside it every operation is a single distance test.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "bench_util.h"

namespace deflect::bench {
namespace {

constexpr std::size_t kPoints = 4096;  // a power of two: the index wraps with a mask

template <std::size_t N>
DeflectorN<N> box_bump_deflector() {
  DeflectorN<N> d;
  const double c[3] = {1.3, 0.1, 0.1};
  for (std::size_t i = 0; i < N; ++i) d.center[i] = c[i];
  d.gravity[0] = -0.5;
  d.radius = 0.8;
  return d;
}

template <std::size_t N>
std::vector<Vec<N>> points_in_ball(const DeflectorN<N>& d) {
  Rng rng(1234 + N);
  std::vector<Vec<N>> pts(kPoints);
  for (auto& p : pts) p = d.center + uniform_in_unit_ball<N>(rng) * d.radius;
  return pts;
}

template <std::size_t N>
void BM_DeflectorTransform(benchmark::State& state) {
  const DeflectorN<N> d = box_bump_deflector<N>();
  const auto pts = points_in_ball(d);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(d.transform(pts[i]));
    i = (i + 1) & (kPoints - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

template <std::size_t N>
void BM_DeflectorJacobian(benchmark::State& state) {
  const DeflectorN<N> d = box_bump_deflector<N>();
  const auto pts = points_in_ball(d);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(d.jacobian(pts[i]));
    i = (i + 1) & (kPoints - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

template <std::size_t N>
void BM_DeflectorInverse(benchmark::State& state) {
  const DeflectorN<N> d = box_bump_deflector<N>();
  // T maps the ball onto itself, so these are also uniform points of the image.
  const auto pts = points_in_ball(d);
  double worst = 0.0;  // round-trip check, outside the timed loop
  for (const auto& q : pts) worst = std::max(worst, length(d.transform(d.inverse(q)) - q));
  if (worst > 1e-9) {
    state.SkipWithError("inverse does not round-trip");
    return;
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(d.inverse(pts[i]));
    i = (i + 1) & (kPoints - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK_TEMPLATE(BM_DeflectorTransform, 3);
BENCHMARK_TEMPLATE(BM_DeflectorJacobian, 3);
BENCHMARK_TEMPLATE(BM_DeflectorInverse, 3);
BENCHMARK_TEMPLATE(BM_DeflectorTransform, 2);
BENCHMARK_TEMPLATE(BM_DeflectorJacobian, 2);
BENCHMARK_TEMPLATE(BM_DeflectorInverse, 2);

}  // namespace
}  // namespace deflect::bench
